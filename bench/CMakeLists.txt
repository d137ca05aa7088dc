# Benchmarks (not tests).
