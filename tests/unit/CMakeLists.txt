# Unit tests (label: unit).
