# Amplitude control, frequency sweeps, cases and damping identification: pure logic on window
# records (no solver, no DDS), shared by the in-process run and the DDS orchestrator.
add_library(pdsim_control STATIC
  amplitude_controller.cc
  case_driver.cc
  case_list.cc
  case_results.cc
  device_placement.cc
  identification.cc
  output_results.cc
  settling.cc)
target_include_directories(pdsim_control PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_control PUBLIC pdsim_adapter_sdk pdsim_messages PRIVATE pdsim_warnings)
