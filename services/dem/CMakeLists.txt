# The particle solver: physics (header-only, host/device), scene loading, CPU backend, CLI.

# Scene files: parse (text format, line/column errors) and validate (field path, value, fix).
add_library(pdsim_scene STATIC
  scene/scene_io.cc
  scene/scene_validate.cc
  scene/cavity_geometry.cc)
target_include_directories(pdsim_scene PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_scene PUBLIC pdsim_messages PRIVATE pdsim_warnings)

# The solver core: set-up of a scene, the CPU reference backend and the library API.
add_library(pdsim_dem STATIC
  core/restitution.cc
  core/contact_table.cc
  core/cavity_model.cc
  core/time_step.cc
  core/motion.cc
  core/packing.cc
  core/scene_setup.cc
  core/settling.cc
  core/solver.cc
  core/checkpoint.cc
  cpu/cell_grid.cc
  cpu/cpu_solver.cc
  cpu/cpu_checkpoint.cc)
target_include_directories(pdsim_dem PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_dem PUBLIC pdsim_scene pdsim_messages OpenMP::OpenMP_CXX
  PRIVATE pdsim_warnings)

# The standalone runner: pdsim-dem run SCENE --out DIR
add_executable(pdsim-dem
  app/main.cc
  app/run_command.cc
  app/output_writers.cc
  app/vtk_writer.cc)
target_link_libraries(pdsim-dem PRIVATE pdsim_dem spdlog::spdlog pdsim_warnings)
