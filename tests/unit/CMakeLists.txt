# Unit tests (label: unit).

# Scene files: parsing, validation messages, cavity geometry.
pdsim_test(test_scene_io unit test_scene_io.cc)
pdsim_test(test_scene_errors unit test_scene_errors.cc)
# Hostile values: every numeric field's range, the set-up's bounded loops and memory.
pdsim_test(test_scene_limits unit test_scene_limits.cc)
pdsim_test(test_contact_laws unit test_contact_laws.cc)
# The contact-law registry: each law complete, CPU and CUDA dispatch, unknown laws refused.
pdsim_test(test_law_registry unit test_law_registry.cc)
pdsim_test(test_checkpoint unit test_checkpoint.cc)
# Checked, atomic writes, appended records, the results directory's lock and clean-up.
pdsim_test(test_files unit test_files.cc)
# Corrupted checkpoints: refused with what is wrong, or harmless (a fixed seed, ~1000 files).
pdsim_test(test_checkpoint_fuzz unit test_checkpoint_fuzz.cc)
pdsim_test(test_determinism unit test_determinism.cc)
pdsim_test(test_batch unit test_batch.cc)
pdsim_test(test_batch_host unit test_batch_host.cc)
pdsim_test(test_solver_options unit test_solver_options.cc)
# The energy ledger's check: the residual's share and the warning past its limit.
pdsim_test(test_ledger_check unit test_ledger_check.cc)
# The command line: messages and exit codes, outputs, restart.
pdsim_test(test_cli unit test_cli.cc)
target_link_libraries(test_cli PRIVATE pdsim_process)
add_dependencies(test_cli pdsim-dem)
# pdsim-dem's results directory: corrupt --restart files, the lock, --force.
pdsim_test(test_dem_results_dir unit test_dem_results_dir.cc)
add_dependencies(test_dem_results_dir pdsim-dem)
# Restart bit for bit, run-to-run reproducibility and batches, on the CUDA backend too.
pdsim_gpu_copy(test_checkpoint)
pdsim_gpu_copy(test_checkpoint_fuzz)
pdsim_gpu_copy(test_determinism)
pdsim_gpu_copy(test_batch)
pdsim_gpu_copy(test_batch_host)
# README.md's layout is the code's: no include points down its list of layers, no folder unlisted.
add_test(NAME readme_layers COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(readme_layers PROPERTIES LABELS unit)
# The bench tools' flags: a bad value is refused with the flag, the value and what to give.
add_test(NAME bench_flags COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_flags.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:pdsim-bench-cpu> $<TARGET_FILE:pdsim-speed-vs-error>
         $<$<TARGET_EXISTS:pdsim-bench-cuda>:$<TARGET_FILE:pdsim-bench-cuda>>)
set_tests_properties(bench_flags PROPERTIES LABELS unit)
# The MBDyn socket protocol against a scripted peer (no MBDyn needed).
pdsim_test(test_mbc_codec unit test_mbc_codec.cc)
target_link_libraries(test_mbc_codec PRIVATE pdsim_builtin_models)
# Child processes from argument vectors: only the standard streams and the passed descriptors
# reach them, arguments verbatim (no shell), failures named.
add_executable(pdsim-test-fd-lister fd_lister.cc)
pdsim_test(test_spawn unit test_spawn.cc)
target_link_libraries(test_spawn PRIVATE pdsim_process)
target_compile_definitions(test_spawn PRIVATE PDSIM_FD_LISTER="$<TARGET_FILE:pdsim-test-fd-lister>")
add_dependencies(test_spawn pdsim-test-fd-lister)
# The run's secret and the envelopes' MAC: wrong key, changed fields, missing MAC; the secret's
# pipe and file and the services' flags for them, with their messages.
pdsim_test(test_run_secret unit test_run_secret.cc)
target_link_libraries(test_run_secret PRIVATE pdsim_cosim OpenSSL::Crypto)
# The run's report: gnuplot without a shell (hostile directory names are text), no empty plots,
# no damping.png without a damping ratio.
pdsim_test(test_run_report unit test_run_report.cc)
target_link_libraries(test_run_report PRIVATE pdsim_report pdsim_process)
# Float's position resolution against a scene's overlaps: the start-up warning and its numbers.
pdsim_test(test_precision_check unit test_precision_check.cc)
target_link_libraries(test_precision_check PRIVATE pdsim_coupling)
