# The co-simulation processes' shared protocol (pdsim_cosim) and the orchestrator `pdsim`.
set(Protobuf_IMPORT_DIRS ${PROJECT_SOURCE_DIR}/messages)  # cosim.proto imports wire/scenario
protobuf_generate_cpp(COSIM_PROTO_SRCS COSIM_PROTO_HDRS cosim/cosim.proto)
add_library(pdsim_cosim STATIC
  ${COSIM_PROTO_SRCS}
  cosim/convert.cc
  cosim/service_args.cc
  cosim/service_base.cc
  cosim/service_checkpoints.cc
  cosim/telemetry.cc
  cosim/window_ledger.cc)
target_include_directories(pdsim_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(pdsim_cosim PUBLIC pdsim_coupling pdsim_transport PRIVATE pdsim_warnings)

# The run's report.md and its plots (gnuplot), from the run's summary.
add_library(pdsim_report STATIC report/run_report.cc report/gear_report.cc)
target_include_directories(pdsim_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pdsim_report PUBLIC pdsim_messages PRIVATE pdsim_files pdsim_process pdsim_warnings)

add_executable(pdsim main.cc run_command.cc run_id.cc case_runner.cc children.cc device_choice.cc results_files.cc
  monitor/monitor_command.cc monitor/run_tap.cc)
# pdsim_envelope: the monitor reads envelopes with its own wildcard-partition subscriber.
target_link_libraries(pdsim PRIVATE pdsim_cosim pdsim_report pdsim_envelope pdsim_process pdsim_warnings)
set_target_properties(pdsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
