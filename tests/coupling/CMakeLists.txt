# The coupling core and the structural models (unit), coupled physics (validation).
function(pdsim_coupling_test name label)
  pdsim_test(${name} ${label} ${ARGN})
  target_link_libraries(${name} PRIVATE pdsim_coupling)
endfunction()

# The SDK a model is written with: the sine excitation's retune, the checkpoint header.
pdsim_test(test_structure_sdk unit test_structure_sdk.cc)
target_link_libraries(test_structure_sdk PRIVATE pdsim_adapter_sdk)
# The SDOF model against its closed form, Newmark's order, checkpoints, the registry.
pdsim_coupling_test(test_structural_models unit test_structural_models.cc)
# Interval kinematics, harmonic fits, the exchange interval, the step handshake's guards.
pdsim_coupling_test(test_coupling_parts unit test_coupling_parts.cc)
# Scenario files: every validation message as the user reads it.
pdsim_coupling_test(test_scenario_errors unit test_scenario_errors.cc)
# The services' checkpoint files, corrupted: refused naming the file, or harmless.
pdsim_coupling_test(test_service_checkpoints unit test_service_checkpoints.cc)
target_link_libraries(test_service_checkpoints PRIVATE pdsim_cosim)
# Hostile values in a scenario: every numeric field's range, a coupled plan's length.
pdsim_coupling_test(test_scenario_limits unit test_scenario_limits.cc)
# The coupled run against closed forms and converged runs.
pdsim_coupling_test(test_coupled_physics validation test_coupled_physics.cc)
# The modal model: cantilever modes against Euler-Bernoulli, one mode against sdof, steady
# state, energy, checkpoints; its validation messages.
pdsim_coupling_test(test_modal_structure unit test_modal_structure.cc)
pdsim_coupling_test(test_modal_errors unit test_modal_errors.cc)
# The modal model coupled: one mode equals the sdof run, the energy balance with a turning box.
pdsim_coupling_test(test_modal_coupled validation test_modal_coupled.cc)
# Amplitude control, sweeps, cases and identification as logic (no solver).
pdsim_coupling_test(test_control unit test_control.cc)
# The shipped control scenarios against docs/references.md §4 (sdof-linear, sdof-impact-damper).
pdsim_coupling_test(test_control_scenarios validation test_control_scenarios.cc)
# Device placement (docs/cosim.md "Devices"): cases x devices -> assignment, the --devices flag, its messages.
pdsim_coupling_test(test_device_placement unit test_device_placement.cc)
# The step handshake over a fake transport: the order of the messages, the numbers against the
# scheme's calls by hand, what each half awaits, a wrong step refused.
pdsim_coupling_test(test_step_handshake unit test_step_handshake.cc)
