# Benchmarks (not tests): numbers go into docs/PERFORMANCE.md with the machine named.
add_executable(pdsim-bench-cpu bench_cpu.cc)
target_include_directories(pdsim-bench-cpu PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(pdsim-bench-cpu PRIVATE pdsim_dem pdsim_warnings)
add_subdirectory(accuracy)
add_subdirectory(transport)

if(PDSIM_HAVE_CUDA)
  add_executable(pdsim-bench-cuda bench_cuda.cc)
  target_include_directories(pdsim-bench-cuda PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(pdsim-bench-cuda PRIVATE pdsim_dem CUDA::cudart pdsim_warnings)
endif()
