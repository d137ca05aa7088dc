# The PARALLEL scheme over DDS (the DEM advances on kinematics extrapolated from k while the
# structure computes k+1) equals the in-process PARALLEL coupling to 1e-12 relative.
source "$(dirname "$0")/common.sh"
sed 's/coupling { scheme: SERIAL }/coupling { scheme: PARALLEL }/' "$SCENARIO" > "$WORK/scenario.pbtxt"
grep -q "scheme: PARALLEL" "$WORK/scenario.pbtxt" || fail "could not set the scheme"
"$PDSIM_COUPLED" "$WORK/scenario.pbtxt" --out "$WORK/in-process" > "$WORK/in-process.log" 2>&1 &
inproc=$!
"$PDSIM" run "$WORK/scenario.pbtxt" --out "$WORK/dds" > "$WORK/dds.log" 2>&1 || { cat "$WORK/dds.log"; fail "pdsim run failed"; }
wait $inproc || { cat "$WORK/in-process.log"; fail "pdsim-coupled failed"; }
grep -q '"scheme": "parallel"' "$WORK/dds/summary.json" || fail "summary.json does not say parallel"
"$COMPARE" "$WORK/in-process/summary.json" "$WORK/dds/summary.json" 1e-12
echo PASS
