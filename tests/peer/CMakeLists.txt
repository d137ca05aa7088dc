# Side-by-side runs against peer codes (label: validation).
pdsim_test(test_liggghts_cylinder validation test_liggghts_cylinder.cc)
target_link_libraries(test_liggghts_cylinder PRIVATE pdsim_process)
