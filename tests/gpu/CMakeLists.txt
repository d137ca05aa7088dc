# CPU against CUDA on the same scene (label gpu; skipped with the reason where no card is found).
pdsim_test(test_cpu_cuda_parity gpu test_cpu_cuda_parity.cc)
target_include_directories(test_cpu_cuda_parity PRIVATE ${PROJECT_SOURCE_DIR})  # bench/pmb_cylinder_scaled.h
# The host's reads of a CUDA run, in the order of its stream.
pdsim_test(test_cuda_host_reads gpu test_cuda_host_reads.cc)
target_include_directories(test_cuda_host_reads PRIVATE ${PROJECT_SOURCE_DIR})  # bench/pmb_cylinder_scaled.h
# The CUDA backend's tuning variables: their errors and the phase clock.
pdsim_test(test_cuda_tuning_env gpu test_cuda_tuning_env.cc)
target_include_directories(test_cuda_tuning_env PRIVATE ${PROJECT_SOURCE_DIR})  # bench/pmb_cylinder_scaled.h
if(PDSIM_HAVE_CUDA)
  # The memory refusal: it fills the card with an allocation of its own, so it runs alone.
  pdsim_test(test_cuda_memory gpu SERIAL test_cuda_memory.cc)
  target_include_directories(test_cuda_memory PRIVATE ${PROJECT_SOURCE_DIR})  # bench/pmb_cylinder_scaled.h
endif()
