# Co-simulation process tests (docs/cosim.md): `pdsim run` with its two services over the
# loopback DDS config. Label integration; each bounded by a TIMEOUT (120 s or less, 240 s for the
# multi-case runs: several times their time on 2 idle cores, for a loaded machine).
# Two summaries compared on every field by reflection (summary_diff.h), and its unit test.
add_library(pdsim_summary_diff STATIC summary_diff.cc)
target_include_directories(pdsim_summary_diff PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pdsim_summary_diff PUBLIC protobuf::libprotobuf PRIVATE pdsim_warnings)
add_executable(cosim_compare_summaries compare_summaries.cc)
target_link_libraries(cosim_compare_summaries PRIVATE pdsim_summary_diff pdsim_messages pdsim_warnings)
pdsim_test(test_summary_diff unit test_summary_diff.cc)
target_link_libraries(test_summary_diff PRIVATE pdsim_summary_diff pdsim_messages)
# A process outside the run that forges its WindowCommands (forged_commands.sh).
add_executable(pdsim-test-forger forger.cc)
target_link_libraries(pdsim-test-forger PRIVATE pdsim_transport pdsim_warnings)

# pdsim_cosim_test(NAME SCRIPT TIMEOUT [EXTRA...]):
#   bash SCRIPT PDSIM PDSIM_COUPLED COMPARE SOURCE_DIR WORK_DIR [EXTRA...]
function(pdsim_cosim_test name script timeout)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:pdsim> $<TARGET_FILE:pdsim-coupled>
            $<TARGET_FILE:cosim_compare_summaries> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT ${timeout})
endfunction()

pdsim_cosim_test(cosim_dds_equals_in_process dds_equals_in_process.sh 120)
pdsim_cosim_test(cosim_kill_dem kill_dem.sh 90)
pdsim_cosim_test(cosim_sigstop_timeout sigstop_timeout.sh 90)
pdsim_cosim_test(cosim_stalled_peer stalled_peer.sh 120)
pdsim_cosim_test(cosim_sigstop_group sigstop_group.sh 150)
pdsim_cosim_test(cosim_two_runs two_runs.sh 120)
pdsim_cosim_test(cosim_parallel_equals_in_process parallel_equals_in_process.sh 120)
pdsim_cosim_test(cosim_bad_scenario bad_scenario.sh 30)
pdsim_cosim_test(cosim_validate validate.sh 60)
pdsim_cosim_test(cosim_dds_security dds_security.sh 180)  # two runs and two monitors: ~25 s
pdsim_cosim_test(cosim_two_hosts two_hosts.sh 180)  # two network namespaces: ~20 s
set_tests_properties(cosim_two_hosts PROPERTIES SKIP_RETURN_CODE 77)
pdsim_cosim_test(cosim_installed installed.sh 240 ${CMAKE_BINARY_DIR})  # install, run, cpack: ~40 s
# What the services would refuse at start-up, refused before launch; --out "", a directory.
pdsim_cosim_test(cosim_refused_before_launch refused_before_launch.sh 60)
pdsim_cosim_test(cosim_monitor_attach monitor_attach.sh 120)
pdsim_cosim_test(cosim_monitor_gone monitor_gone.sh 120)

pdsim_cosim_test(cosim_kill_adapter kill_dem.sh 90 adapter-sdof)  # same script, the other victim
pdsim_cosim_test(cosim_kill_orchestrator_settling kill_orchestrator_settling.sh 90)
pdsim_cosim_test(cosim_guard_stop guard_stop.sh 60)
# The prescribed structure over DDS against the standalone particle solver (pdsim-dem).
pdsim_cosim_test(cosim_prescribed_equals_standalone prescribed_equals_standalone.sh 60 $<TARGET_FILE:pdsim-dem>)
# Amplitude control + sweep over DDS, two cases at once, against the in-process driver.
pdsim_cosim_test(cosim_controlled_cases controlled_cases.sh 240)
# pdsim run --resume after kill -9 of the orchestrator: the same windows bit for bit, none redone.
pdsim_cosim_test(cosim_resume resume.sh 240)  # three runs of 3 cases; ~50 s on 2 idle cores
# An interrupt in a checkpoint wait: both results files agree; corrupt checkpoints refused by
# --resume (exit 2, the file and what is wrong); the good one resumes bit for bit.
pdsim_cosim_test(cosim_interrupted_checkpoint interrupted_checkpoint.sh 180)
# One run per results directory: the lock, --force, only pdsim's files replaced.
pdsim_cosim_test(cosim_results_dir results_dir.sh 120)
# A disk that fills during pdsim-dem run and pdsim run (a small tmpfs; root, else skipped).
pdsim_cosim_test(cosim_full_disk full_disk.sh 180 $<TARGET_FILE:pdsim-dem>)
set_tests_properties(cosim_full_disk PROPERTIES SKIP_RETURN_CODE 77)
# Device placement: four cases over --devices 0,1 on CPU particle solvers, and bad device lists.
pdsim_cosim_test(cosim_device_placement device_placement.sh 90)
# Batches: cases sharing one particle solver process equal the unbatched run exactly; bad --batch.
pdsim_cosim_test(cosim_batch batch.sh 180)
# The gear pair with particle-filled holes over DDS against the in-process run (two cases: with
# particles and the scenario's own case without), reductions and report.
pdsim_cosim_test(cosim_gear_dds_equals_in_process gear_dds_equals_in_process.sh 240)
# Forged WindowCommands from a process outside the run: refused, the results unchanged.
pdsim_cosim_test(cosim_forged_commands forged_commands.sh 180 $<TARGET_FILE:pdsim-test-forger>)
# Every socket of the run's processes on 127.0.0.1; gnuplot and MBDyn inherit 0, 1, 2 only.
pdsim_cosim_test(cosim_loopback_sockets loopback_sockets.sh 180 $<TARGET_FILE:pdsim-test-fd-lister>)
# Quotes, ; and $( ) in the scenario's name, outputs.directory and --out: data, never a command.
pdsim_cosim_test(cosim_hostile_names hostile_names.sh 120)
# A particle solver started by hand with the run's secret file; refused without it.
pdsim_cosim_test(cosim_external_service external_service.sh 120)
# services.dem.wait_timeout: an external particle solver that never comes fails the run in time.
pdsim_cosim_test(cosim_launch_wait_timeout launch_wait_timeout.sh 120)
