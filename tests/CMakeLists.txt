# pdsim_test(NAME LABEL SOURCES...): one GoogleTest program registered with CTest.
function(pdsim_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pdsim_dem GTest::gtest GTest::gtest_main pdsim_warnings)
  target_compile_definitions(${name} PRIVATE
    PDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PDSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()
include(GoogleTest)

add_subdirectory(unit)
add_subdirectory(validation)
add_subdirectory(peer)
