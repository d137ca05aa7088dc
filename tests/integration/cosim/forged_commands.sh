# A process outside the run joins its DDS partition with the run id (it is on the services'
# command lines) and publishes WindowCommands claiming to be the orchestrator, with another
# amplitude, ahead of every real one. The services must refuse them (their MAC is missing or
# made with another key) and say so; the run's results equal an undisturbed run's.
source "$(dirname "$0")/common.sh"
FORGER=$6
"$PDSIM" run "$SCENARIO" --out "$WORK/reference" > "$WORK/reference.log" 2>&1 || { cat "$WORK/reference.log"; fail "the undisturbed run failed"; }

"$PDSIM" run "$SCENARIO" --out "$WORK/forged" > "$WORK/forged.log" 2>&1 &
orchestrator=$!
deadline=$((SECONDS + 30))
until run_id=$(sed -n 's/^run \([^ ]*\): scenario.*/\1/p' "$WORK/forged.log" 2>/dev/null) && [ -n "$run_id" ]; do
  [ $SECONDS -lt $deadline ] || fail "pdsim never printed its run id"
  sleep 0.1
done
# One forger sends no MAC, the other one made with a key of its own.
"$FORGER" "$run_id" 0 6 300 > "$WORK/forger.log" 2>&1 &
forger=$!
"$FORGER" "$run_id" 0 7 300 random-key > "$WORK/keyed-forger.log" 2>&1 &
keyed_forger=$!
rc=0; wait $orchestrator || rc=$?
kill $forger $keyed_forger 2>/dev/null || true
wait $forger $keyed_forger 2>/dev/null || true
cat "$WORK/forged.log" "$WORK/forger.log" "$WORK/keyed-forger.log"

for log in forger keyed-forger; do
  grep -q "^forger: forging commands" "$WORK/$log.log" || fail "the $log sent nothing (test is void)"
done
[ $rc -eq 0 ] || fail "pdsim exited $rc under forged commands"
# Column 5 of windows.csv: the excitation amplitude each window ran at.
wrong=$(paste -d, <(cut -d, -f5 "$WORK/reference/windows.csv") <(cut -d, -f5 "$WORK/forged/windows.csv") |
        awk -F, 'NR > 1 && $1 != $2' | wc -l)
total=$(($(wc -l < "$WORK/forged/windows.csv") - 1))
[ "$wrong" -eq 0 ] || fail "$wrong of $total windows ran at a forged excitation"
"$COMPARE" "$WORK/reference/summary.json" "$WORK/forged/summary.json" 0 || fail "the forged run's windows differ"
for service in dem-0 adapter-sdof; do
  for verdict in missing wrong; do
    grep -Eq "pdsim_window_command \(run $run_id, service $service\): dropped step [0-9]+ from \"orchestrator\": its MAC is $verdict" "$WORK/forged.log" ||
      fail "$service did not log the forged commands (MAC $verdict) it dropped"
  done
done
echo PASS
