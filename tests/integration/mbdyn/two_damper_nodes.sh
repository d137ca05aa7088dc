# Two damper nodes (two-arms.mbd/.pbtxt): body "a" (one ball, 0.1 m out along x) on node 1 at
# 2 turns a second, body "b" (two balls in a row, 0.06 m out along y) on node 2 at 1.5 turns a
# second the other way. Each node's joint reaction must be minus its own body's wrench: the
# closed form of its balls at rest against the outer end of its tube (as rotating_offset.sh).
# The two wrenches differ in direction (x against y), size (one ball against two) and rate, so
# a wrench sent to the wrong node, or kinematics taken from the wrong node, fails by far more
# than the tolerance, 2e-3 of each vector's magnitude (rotating_offset.sh says why).
source "$(dirname "$0")/common.sh"
HERE=$(dirname "$0")
mbdyn_copy "$HERE/two-arms.mbd" "$WORK/two-arms.mbd"
scenario_copy "$HERE/two-arms.pbtxt" "$WORK/two-arms.pbtxt" "$WORK/two-arms.mbd"
"$PDSIM" run "$WORK/two-arms.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 \
  || { cat "$WORK/run.log"; fail "the two-arm run failed"; }
no_mbdyn_left "$WORK/two-arms.mbd"
MASS=$(python3 -c 'import math; print(7850 * 4 / 3 * math.pi * 0.003**3)')
JNT="$WORK/mbdyn-two-arms/mbdyn.jnt"
bad=0
python3 "$HERE/resting_wrench.py" "$JNT" 101 "$(python3 -c 'import math; print(4 * math.pi)')" \
  "$MASS" 5000 2e-3 0.107,0,-0.001 || bad=1
# body b: the outer ball at 0.06 + 0.015 - 0.003, the inner one a diameter further in
python3 "$HERE/resting_wrench.py" "$JNT" 102 "$(python3 -c 'import math; print(-3 * math.pi)')" \
  "$MASS" 5000 2e-3 0,0.072,-0.0005 0,0.066,-0.0005 || bad=1
[ $bad -eq 0 ] || fail "a node's reaction differs from the closed form of its own body"
echo PASS
