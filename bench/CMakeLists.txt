# Benchmarks (not tests): numbers go into docs/PERFORMANCE.md with the machine named.
add_executable(pdsim-bench-cpu bench_cpu.cc)
target_include_directories(pdsim-bench-cpu PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(pdsim-bench-cpu PRIVATE pdsim_dem pdsim_warnings)
