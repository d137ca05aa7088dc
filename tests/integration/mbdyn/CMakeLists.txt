# Co-simulation with a real MBDyn (docs/mbdyn.md): label integration. Each test finds `mbdyn` on
# PATH or through $MBDYN and exits 77 (skipped, with the reason) when neither is there.
# pdsim_mbdyn_test(NAME SCRIPT TIMEOUT [EXTRA...]): bash SCRIPT PDSIM SOURCE_DIR WORK_DIR [EXTRA...]
function(pdsim_mbdyn_test name script timeout)
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:pdsim> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT ${timeout} SKIP_RETURN_CODE 77)
endfunction()

# scenarios/mbdyn/sdof-damper.pbtxt against the built-in sdof model: window RMS and damper
# dissipation within 1%.
pdsim_mbdyn_test(mbdyn_sdof_equals_builtin sdof_equals_builtin.sh 300)
# MBDyn failing (bad input, node-count mismatch, final time reached), a leftover socket, a
# time-step mismatch: clear messages naming the MBDyn log, non-zero exit, nothing left running.
pdsim_mbdyn_test(mbdyn_faults faults.sh 180)
# Two cases (a friction study) without output_prefix: each case's MBDyn files in its results dir,
# over DDS and in one process.
pdsim_mbdyn_test(mbdyn_cases_keep_their_output cases_keep_their_output.sh 300 $<TARGET_FILE:pdsim-coupled>)
# The flexible cantilever (scenarios/mbdyn/cantilever-damper.pbtxt) runs two windows.
pdsim_mbdyn_test(mbdyn_cantilever_runs cantilever_runs.sh 300)
# The same scenario under amplitude control (sweep 18-22 Hz at 0.5 g, zeta 0.05) with sdof and with MBDyn:
# controlled RMS and identified damping ratio within 1%.
pdsim_mbdyn_test(mbdyn_damping_ratio_equals_builtin damping_ratio_equals_builtin.sh 900)
# TIGHT (the particles repeat each interval on MBDyn's iterates) against LOOSE on the sdof
# damper: every window's RMS within 1%, dissipation over windows 5-9 within 2%; TIGHT over DDS
# equals TIGHT in one process to 1e-12.
pdsim_mbdyn_test(mbdyn_tight_agrees_with_loose tight_agrees_with_loose.sh 600
                 $<TARGET_FILE:pdsim-coupled> $<TARGET_FILE:cosim_compare_summaries>)
# A damper at an offset on a node turning at a constant rate: the MBDyn joint's reaction against
# the closed form of a ball at rest in the turning cavity (force and moment about the node).
pdsim_mbdyn_test(mbdyn_rotating_offset rotating_offset.sh 300)
# Two damper nodes turning at different rates with different bodies: each node's reaction is its
# own body's closed-form wrench.
pdsim_mbdyn_test(mbdyn_two_damper_nodes two_damper_nodes.sh 300)
