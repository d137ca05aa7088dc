# The gear pair (structure { gear { ... } }): its equations against closed forms, its scene and
# validation, and the coupled runs with particles in its holes.
function(pdsim_gear_test name label)
  pdsim_test(${name} ${label} ${ARGN})
  target_link_libraries(${name} PRIVATE pdsim_coupling)
endfunction()

# Natural frequencies, FRF, observed order, energy of jumps and backlash (no particles).
pdsim_gear_test(test_gear_dynamics validation test_gear_dynamics.cc)
# The generated scene, the cases (baseline, studies), geometry, kinematics, checkpoints.
pdsim_gear_test(test_gear_scene unit test_gear_scene.cc)
# Every structure.gear field's validation message, as the user reads it.
pdsim_gear_test(test_gear_errors unit test_gear_errors.cc)
# Coupled with the particles: a grain on the outer wall, the angle over many revolutions, the
# locked limit against the added inertia.
pdsim_gear_test(test_gear_coupled validation test_gear_coupled.cc)
