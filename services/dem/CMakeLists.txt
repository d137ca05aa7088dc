# The particle solver: physics (header-only, host/device), scene loading, CPU backend, CLI.

# Scene files: parse (text format, line/column errors) and validate (field path, value, fix).
add_library(pdsim_scene STATIC
  scene/scene_io.cc
  scene/scene_validate.cc
  scene/scene_check.cc
  scene/problem_list.cc
  scene/direction.cc
  scene/settings_validate.cc
  scene/material_validate.cc
  scene/contact_validate.cc
  scene/contact_laws.cc
  scene/interaction_validate.cc
  scene/body_validate.cc
  scene/cavity_validate.cc
  scene/particle_set_validate.cc
  scene/explicit_validate.cc
  scene/packing_validate.cc
  scene/value_range.cc
  scene/cavity_geometry.cc
  scene/poured_validate.cc)
target_include_directories(pdsim_scene PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_scene PUBLIC pdsim_messages pdsim_files PRIVATE pdsim_warnings)

# The solver core: set-up of a scene, the CPU reference backend and the library API.
add_library(pdsim_dem STATIC
  core/restitution.cc
  core/contact_table.cc
  core/law_setup.cc
  core/cavity_model.cc
  core/time_step.cc
  core/motion.cc
  core/packing.cc
  core/poured_packing.cc
  core/scene_setup.cc
  core/settling.cc
  core/solver.cc
  core/batch_host.cc
  core/checkpoint.cc
  core/checkpoint_state.cc
  core/guard_report.cc
  core/ledger_check.cc
  core/precision_check.cc
  cpu/cell_grid.cc
  cpu/cpu_solver.cc
  cpu/cpu_checkpoint.cc)
target_include_directories(pdsim_dem PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_dem PUBLIC pdsim_scene pdsim_messages OpenMP::OpenMP_CXX
  PRIVATE pdsim_warnings)

# The CUDA backend: kernels in .cu files (physics from physics/*.h), host engine in .cc.
if(PDSIM_HAVE_CUDA)
  target_sources(pdsim_dem PRIVATE
    cuda/cell_sort.cu
    cuda/cuda_engine.cc
    cuda/cuda_engine_run.cc
    cuda/cuda_engine_io.cc
    cuda/cuda_solver.cc)
  target_compile_definitions(pdsim_dem PRIVATE PDSIM_HAVE_CUDA=1)
  target_compile_options(pdsim_dem PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr>)
  # Each kernel file is compiled once per precision (PDSIM_CUDA_REAL, cuda/precision_unit.cuh),
  # each with its own rounding rules. Double: --fmad=false, the CPU backend's roundings op for op
  # (CPU-vs-GPU trajectories agree to 1e-9). Float, whose parity is 1% on time averages: a * b + c
  # fused into one FMA, and division and square root approximate (2 ulp, not IEEE-rounded), which
  # drops their slow-path checks from every contact: 10^4 on an H100 10.4 -> 9.4 us a step
  # (docs/PERFORMANCE.md, Design of the CUDA kernels; the parity in docs/VALIDATION-CUDA.md).
  set(PDSIM_CUDA_FLOAT_FLAGS "--fmad=true;--prec-div=false;--prec-sqrt=false" CACHE STRING
      "nvcc options of the float kernels")
  set(PDSIM_CUDA_DOUBLE_FLAGS "--fmad=false" CACHE STRING "nvcc options of the double kernels")
  foreach(kernels integrate_kernels neighbor_kernels force_kernels persistent_kernel)
    foreach(real float double)
      string(TOUPPER ${real} REAL)
      set(unit ${CMAKE_CURRENT_BINARY_DIR}/cuda/${kernels}_${real}.cu)
      # A file that instantiated both precisions itself would be compiled twice, and the linker
      # would keep one copy of each launcher, with either unit's roundings.
      file(CONFIGURE OUTPUT ${unit} CONTENT "#include \"dem/cuda/${kernels}.cu\"
#ifndef PDSIM_CUDA_PRECISION_UNIT
#error \"${kernels}.cu must include dem/cuda/precision_unit.cuh and instantiate its launchers in Real only\"
#endif
")
      target_sources(pdsim_dem PRIVATE ${unit})
      set_source_files_properties(${unit} PROPERTIES COMPILE_DEFINITIONS PDSIM_CUDA_REAL=${real}
                                  COMPILE_OPTIONS "${PDSIM_CUDA_${REAL}_FLAGS}")
    endforeach()
  endforeach()
  # The CUDA runtime linked in: the programs then need only the card's driver (libcuda, which the
  # runtime loads), not the toolkit's libcudart on the library path, installed or packaged.
  target_link_libraries(pdsim_dem PUBLIC CUDA::cudart_static PRIVATE spdlog::spdlog)
else()
  target_compile_definitions(pdsim_dem PRIVATE PDSIM_HAVE_CUDA=0)
endif()

# The standalone runner: pdsim-dem run SCENE --out DIR
add_executable(pdsim-dem
  app/main.cc
  app/run_command.cc
  app/output_writers.cc
  app/vtk_writer.cc)
target_link_libraries(pdsim-dem PRIVATE pdsim_dem spdlog::spdlog pdsim_warnings)
