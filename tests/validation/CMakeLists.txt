# Physics against references (label: validation).
