# pdsim-adapter: any registered structural model as a DDS service (docs/cosim.md).
add_executable(pdsim-adapter main.cc structure_service.cc)
target_link_libraries(pdsim-adapter PRIVATE pdsim_cosim pdsim_builtin_models pdsim_warnings)
set_target_properties(pdsim-adapter PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
