# pdsim_test(NAME LABEL SOURCES...): one GoogleTest program registered with CTest.
function(pdsim_test name label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "SERIAL" "" "")  # SERIAL: its tests run alone
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS} ${PROJECT_SOURCE_DIR}/tests/test_environment.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE pdsim_dem GTest::gtest GTest::gtest_main pdsim_warnings)
  target_compile_definitions(${name} PRIVATE
    PDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PDSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(serial)
  if(arg_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ${serial} DISCOVERY_TIMEOUT 60)
endfunction()
# pdsim_gpu_copy(NAME): the program's tests once more on the CUDA backend (label gpu; each test
# skips with the reason where no card is found).
function(pdsim_gpu_copy name)
  if(PDSIM_HAVE_CUDA)
    gtest_discover_tests(${name} TEST_PREFIX "cuda." PROPERTIES LABELS gpu
      ENVIRONMENT PDSIM_TEST_BACKEND=cuda SKIP_RETURN_CODE 77 DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
include(GoogleTest)

add_subdirectory(unit)
add_subdirectory(validation)
add_subdirectory(peer)
add_subdirectory(gpu)
add_subdirectory(coupling)
add_subdirectory(gear)
add_subdirectory(integration)
