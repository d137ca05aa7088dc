# scenarios/mbdyn/cantilever-damper.pbtxt (beam3 cantilever, horizontal damper at the tip) runs
# two windows over DDS with MBDyn at its starting amplitude (its amplitude control replaced by
# a fixed length): finite, non-zero response and damper dissipation.
source "$(dirname "$0")/common.sh"
mbdyn_copy "$SRC/scenarios/mbdyn/cantilever.mbd" "$WORK/cantilever.mbd"
sed -e '/^control {/,/^}/c\control { periods_per_window: 1 windows: 2 }' \
  "$SRC/scenarios/mbdyn/cantilever-damper.pbtxt" > "$WORK/two-windows.pbtxt"
grep -q "windows: 2 }" "$WORK/two-windows.pbtxt" || fail "could not replace the control block"
scenario_copy "$WORK/two-windows.pbtxt" "$WORK/cantilever.pbtxt" "$WORK/cantilever.mbd"
"$PDSIM" run "$WORK/cantilever.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 \
  || { cat "$WORK/run.log"; fail "the cantilever run failed"; }
cat "$WORK/run/windows.csv"
no_mbdyn_left "$WORK/cantilever.mbd"
awk -F, 'NR > 1 { if (!($6 > 0) || !($12 > 0)) bad++ } END { exit bad > 0 }' "$WORK/run/windows.csv" \
  || fail "a window has no response or no damper dissipation"
[ "$(wc -l < "$WORK/run/windows.csv")" -eq 3 ] || fail "windows.csv should have 2 rows"
echo PASS
