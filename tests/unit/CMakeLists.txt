# Unit tests (label: unit).

# Scene files: parsing, validation messages, cavity geometry.
pdsim_test(test_scene_io unit test_scene_io.cc)
pdsim_test(test_scene_errors unit test_scene_errors.cc)
pdsim_test(test_contact_laws unit test_contact_laws.cc)
pdsim_test(test_checkpoint unit test_checkpoint.cc)
pdsim_test(test_determinism unit test_determinism.cc)
pdsim_test(test_batch unit test_batch.cc)
pdsim_test(test_solver_options unit test_solver_options.cc)
# The energy ledger's check: the residual's share and the warning past its limit.
pdsim_test(test_ledger_check unit test_ledger_check.cc)
# The command line: messages and exit codes, outputs, restart.
pdsim_test(test_cli unit test_cli.cc)
add_dependencies(test_cli pdsim-dem)
# Restart bit for bit, run-to-run reproducibility and batches, on the CUDA backend too.
pdsim_gpu_copy(test_checkpoint)
pdsim_gpu_copy(test_determinism)
pdsim_gpu_copy(test_batch)
# The bench tools' flags: a bad value is refused with the flag, the value and what to give.
add_test(NAME bench_flags COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_flags.sh ${PROJECT_SOURCE_DIR}
         $<TARGET_FILE:pdsim-bench-cpu> $<$<TARGET_EXISTS:pdsim-bench-cuda>:$<TARGET_FILE:pdsim-bench-cuda>>)
set_tests_properties(bench_flags PROPERTIES LABELS unit)
# The MBDyn socket protocol against a scripted peer (no MBDyn needed).
pdsim_test(test_mbc_codec unit test_mbc_codec.cc)
target_link_libraries(test_mbc_codec PRIVATE pdsim_builtin_models)
# Float's position resolution against a scene's overlaps: the start-up warning and its numbers.
pdsim_test(test_precision_check unit test_precision_check.cc)
target_link_libraries(test_precision_check PRIVATE pdsim_coupling)
