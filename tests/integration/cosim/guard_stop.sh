# A guard in the particle service (an overlap, from forcing the SDOF damper 10^4 times harder)
# stops `pdsim run` with exit code 3, naming the service, the exchange step and the guard. The
# service reports FAILED and then exits; the orchestrator may reap the exit before the status
# arrives, so it waits a moment for that status. Three runs, each must name the guard; then one
# that trips a guard while settling, before the coupling.
source "$(dirname "$0")/common.sh"
sed -e 's/force { amplitude: 3 frequency: 20 }/force { amplitude: 30000 frequency: 20 }/' \
    -e 's/name: "sdof-damper"$/name: "sdof-guard"/' "$SCENARIO" > "$WORK/guard.pbtxt"
grep -q "amplitude: 30000" "$WORK/guard.pbtxt" || fail "the scenario's force line changed: update this test"
for k in 1 2 3; do
  rc=0; "$PDSIM" run "$WORK/guard.pbtxt" --out "$WORK/run$k" > "$WORK/run$k.log" 2>&1 || rc=$?
  [ $rc -eq 3 ] || { cat "$WORK/run$k.log"; fail "run $k exited $rc, not 3 (a guard stop)"; }
  grep -Eq "run failed: dem-0 failed at coupling step [0-9]+: guard: guard \`overlap\` stopped the run at step [0-9]+" \
    "$WORK/run$k.log" || { cat "$WORK/run$k.log"; fail "run $k does not name dem-0's overlap guard"; }
  grep -q '"completed": false' "$WORK/run$k/summary.json" || fail "run $k: summary.json should say completed: false"
done
# A guard while the DEM settles its packing (gravity 10^4 g): before any coupling step, and the
# message says so instead of leaving "coupling step 0" to explain it.
sed -e 's/gravity { z: -9.81 }/gravity { z: -98100 }/' -e 's/name: "sdof-damper"$/name: "sdof-settle-guard"/' \
    "$SCENARIO" > "$WORK/settle.pbtxt"
grep -q "z: -98100" "$WORK/settle.pbtxt" || fail "the scenario's gravity line changed: update this test"
rc=0; "$PDSIM" run "$WORK/settle.pbtxt" --out "$WORK/settle" > "$WORK/settle.log" 2>&1 || rc=$?
[ $rc -eq 3 ] || { cat "$WORK/settle.log"; fail "the settling run exited $rc, not 3 (a guard stop)"; }
grep -Eq "dem-0 failed at coupling step 0: guard: while settling the packing, before the coupling: guard \`[a-z]+\` stopped the run" \
  "$WORK/settle.log" || { cat "$WORK/settle.log"; fail "the settling run does not say the guard stopped the settling"; }
echo "PASS (3 runs, exit 3, the guard named; a guard while settling says so)"
