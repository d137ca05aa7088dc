# (a) scenarios/sdof-damper.pbtxt over DDS (3 processes) equals the in-process coupling
# (pdsim-coupled, the coupling core's driver) on every field of the summary, numbers to 1e-12
# relative (compare_summaries.cc: wall time and placement exempt); its window lines tell the
# case's progress.
source "$(dirname "$0")/common.sh"
"$PDSIM_COUPLED" "$SCENARIO" --out "$WORK/in-process" > "$WORK/in-process.log" 2>&1 &
inproc=$!
"$PDSIM" run "$SCENARIO" --out "$WORK/dds" > "$WORK/dds.log" 2>&1 || { cat "$WORK/dds.log"; fail "pdsim run failed"; }
wait $inproc || { cat "$WORK/in-process.log"; fail "pdsim-coupled failed"; }
cat "$WORK/dds.log"
"$COMPARE" "$WORK/in-process/summary.json" "$WORK/dds/summary.json" 1e-12
[ "$(wc -l < "$WORK/dds/windows.csv")" -eq 11 ] || fail "windows.csv should have 10 rows"
grep -q '"completed": true' "$WORK/dds/summary.json" || fail "summary.json not completed"
# Each window line tells the case's progress (10 windows: the count is fixed) and its ETA.
grep -q '^window  0 .*  \[1/10, ETA [0-9]* s\]$' "$WORK/dds.log" || fail "window 0's line has no progress"
grep -q '^window  9 .*  \[10/10, ETA 0 s\]$' "$WORK/dds.log" || fail "window 9's line has no progress"
echo PASS
