# Speed against error: step size, precision, contact model and softening on the Hertz impact,
# the PMB cylinder and a spinning disk's holes; bench/accuracy/run.sh plots the table.
add_executable(pdsim-speed-vs-error
  main.cc
  rotating_case.cc
  hertz_case.cc
  pmb_case.cc
  csv_rows.cc)
# tests/: impact_fixture.h includes tests/test_backend.h (the test suite's backend choice).
target_include_directories(pdsim-speed-vs-error PRIVATE
  ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/validation)
# impact_fixture.h (the Hertz impact set-up shared with the validation tests) reports through
# GoogleTest's ADD_FAILURE, so the program links gtest (not gtest_main).
target_link_libraries(pdsim-speed-vs-error PRIVATE pdsim_dem GTest::gtest pdsim_warnings)
target_compile_definitions(pdsim-speed-vs-error PRIVATE PDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
