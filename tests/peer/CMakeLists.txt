# Side-by-side runs against peer codes (label: validation).
