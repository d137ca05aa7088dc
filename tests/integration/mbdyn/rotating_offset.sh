# A damper at an offset on a rotating MBDyn node (rotating-arm.mbd/.pbtxt): one ball resting
# against the outer end of a tube 0.1 m out on an arm turning at 2 turns a second. The MBDyn
# joint that drives the node reports the reaction, minus the particles' wrench on the node:
# force m (g + omega^2 rho x) and moment about the node rho x force, rho = 0.107 m (offset 0.1 +
# half the tube 0.01 - the ball's radius 0.003) and 1 mm below the tube's axis. Averaged over
# the second window (the ball is at rest from about 0.2 s on). Tolerance 2e-3 of each vector's
# magnitude, twice the largest known error: the LOOSE wrench, a mean over the step, lags the
# node's frame by omega dt / 2 = 6.3e-4 rad, which tilts the force by that and puts
# rho F omega dt / 2 = 1e-3 of |moment| about z; contact overlaps (2e-7 m) move rho by 2e-6. A
# wrong offset, moment arm or frame acceleration errs by far more (without the offset the
# centrifugal force and the moment would be 1/15 of theirs).
source "$(dirname "$0")/common.sh"
HERE=$(dirname "$0")
run_mbdyn_pair "$HERE" rotating-arm
python3 "$HERE/resting_wrench.py" "$WORK/mbdyn-rotating-arm/mbdyn.jnt" 101 2 0.003 5000 2e-3 0.107,0,-0.001 \
  || fail "the reaction differs from the closed form"
echo PASS
