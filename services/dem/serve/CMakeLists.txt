# pdsim-dem-serve: the particle solver as a DDS service (docs/cosim.md). Next to `pdsim`, which
# finds it there.
add_executable(pdsim-dem-serve main.cc dem_service.cc)
target_include_directories(pdsim-dem-serve PRIVATE ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim-dem-serve PRIVATE pdsim_cosim pdsim_warnings)
set_target_properties(pdsim-dem-serve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
