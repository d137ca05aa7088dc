# Two damper nodes (two-arms.mbd/.pbtxt): body "a" (one ball, 0.1 m out along x) on node 1 at
# 2 turns a second, body "b" (two balls in a row, 0.06 m out along y) on node 2 at 1.5 turns a
# second the other way. Each node's joint reaction must be minus its own body's wrench: the
# closed form of its balls at rest against the outer end of its tube (as rotating_offset.sh).
# The two wrenches differ in direction (x against y), size (one ball against two) and rate, so
# a wrench sent to the wrong node, or kinematics taken from the wrong node, fails by far more
# than the tolerance, 2e-3 of each vector's magnitude (rotating_offset.sh says why).
source "$(dirname "$0")/common.sh"
HERE=$(dirname "$0")
run_mbdyn_pair "$HERE" two-arms
JNT="$WORK/mbdyn-two-arms/mbdyn.jnt"
bad=0
python3 "$HERE/resting_wrench.py" "$JNT" 101 2 0.003 5000 2e-3 0.107,0,-0.001 || bad=1
# body b: the outer ball at 0.06 + 0.015 - 0.003, the inner one a diameter further in
python3 "$HERE/resting_wrench.py" "$JNT" 102 -1.5 0.003 5000 2e-3 0,0.072,-0.0005 0,0.066,-0.0005 || bad=1
[ $bad -eq 0 ] || fail "a node's reaction differs from the closed form of its own body"
echo PASS
