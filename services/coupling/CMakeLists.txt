# The coupling core: the two sides of the step handshake (StructureSide, DemSide) and the
# handshake itself (step_handshake.h, which every transport drives), the interval
# kinematics the particle solver sees, the schemes, the in-process driver and the scenario
# files. No DDS here: the transport (services/transport) wraps these classes into processes.
add_library(pdsim_coupling STATIC
  interval_kinematics.cc
  structure_side.cc
  dem_side.cc
  step_handshake.cc
  window_stats.cc
  damper_losses.cc
  window_files.cc
  window_ledger.cc
  coupled_run.cc
  scenario_io.cc
  case_preflight.cc
  run_coupled.cc)
target_include_directories(pdsim_coupling PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_coupling PUBLIC pdsim_control pdsim_adapter_sdk pdsim_builtin_models pdsim_dem
  PRIVATE pdsim_warnings)

# pdsim-coupled SCENARIO [--out DIR]: the in-process runner (until `pdsim run` wraps it).
add_executable(pdsim-coupled main.cc)
target_link_libraries(pdsim-coupled PRIVATE pdsim_coupling pdsim_warnings)
