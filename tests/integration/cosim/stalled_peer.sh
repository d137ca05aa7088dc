# (d) A live service that stalls for three liveliness leases (SIGSTOP 3 s, then SIGCONT), as
# its lease thread would on a host loaded far beyond its cores: its writers lose liveliness,
# but it still runs, so nobody may call it dead. The run finishes, equal to an undisturbed one
# (the step timeout, 30 s by default, is what catches a peer that never comes back).
source "$(dirname "$0")/common.sh"
"$PDSIM" run "$SCENARIO" --out "$WORK/run" > "$WORK/run.log" 2>&1 &
orchestrator=$!
dem=$(child_pid "$WORK/run.log" dem-0)
wait_rows "$WORK/run/windows.csv" 1 60
kill -STOP "$dem"
sleep 3
kill -CONT "$dem"
rc=0; wait $orchestrator || rc=$?
cat "$WORK/run.log"
grep -q "writer dem-0 lost liveliness" "$WORK/run.log" || fail "the stall did not lapse dem-0's lease (test is void)"
[ $rc -eq 0 ] || fail "pdsim exited $rc after dem-0 stalled for 3 leases and went on"
"$PDSIM" run "$SCENARIO" --out "$WORK/reference" > "$WORK/reference.log" 2>&1 || fail "the undisturbed run failed"
"$COMPARE" "$WORK/run/summary.json" "$WORK/reference/summary.json" 0 || fail "the stalled run's windows differ"
echo PASS
