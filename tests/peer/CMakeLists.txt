# Side-by-side runs against peer codes (label: validation).
pdsim_test(test_liggghts_cylinder validation test_liggghts_cylinder.cc)
