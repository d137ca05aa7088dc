# pdsim_process: child processes started from argument vectors (never through a shell), with
# only the descriptors they are meant to have; every program of the tree that starts one uses it.
add_library(pdsim_process STATIC spawn.cc)
target_include_directories(pdsim_process PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pdsim_process PRIVATE pdsim_warnings)
set_target_properties(pdsim_process PROPERTIES POSITION_INDEPENDENT_CODE ON)
