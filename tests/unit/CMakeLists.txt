# Unit tests (label: unit).

# Scene files: parsing, validation messages, cavity geometry.
pdsim_test(test_scene_io unit test_scene_io.cc)
pdsim_test(test_scene_errors unit test_scene_errors.cc)
