# The coupling core and the structural models (unit), coupled physics (validation).
function(pdsim_coupling_test name label)
  pdsim_test(${name} ${label} ${ARGN})
  target_link_libraries(${name} PRIVATE pdsim_coupling)
endfunction()

# The SDOF model against its closed form, Newmark's order, checkpoints, the registry.
pdsim_coupling_test(test_structural_models unit test_structural_models.cc)
# Interval kinematics, harmonic fits, the exchange interval, the step handshake's guards.
pdsim_coupling_test(test_coupling_parts unit test_coupling_parts.cc)
# Scenario files: every validation message as the user reads it.
pdsim_coupling_test(test_scenario_errors unit test_scenario_errors.cc)
# The coupled run against closed forms and converged runs.
pdsim_coupling_test(test_coupled_physics validation test_coupled_physics.cc)
