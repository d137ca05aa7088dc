# The orchestrator `pdsim` and its run report.
# The run's report.md and its plots (gnuplot), from the run's summary.
add_library(pdsim_report STATIC report/run_report.cc report/gear_report.cc)
target_include_directories(pdsim_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pdsim_report PUBLIC pdsim_messages PRIVATE pdsim_files pdsim_process pdsim_warnings)

add_executable(pdsim main.cc run_command.cc validate_command.cc run_id.cc case_runner.cc shared_particle_solver.cc children.cc device_choice.cc results_files.cc
  monitor/monitor_command.cc monitor/run_tap.cc)
# pdsim_envelope: the monitor reads envelopes with its own wildcard-partition subscriber.
target_link_libraries(pdsim PRIVATE pdsim_cosim pdsim_report pdsim_envelope pdsim_process pdsim_warnings)
set_target_properties(pdsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
