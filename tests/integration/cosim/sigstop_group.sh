# (e) The whole run stopped (SIGSTOP of its process group: a suspended terminal, a frozen
# machine) for longer than the step timeout, then continued: every process was stopped, no peer
# fell silent while its waiter ran, so no step wait may time out. Twice, step_timeout 2 s, stops
# of 5 s. Before the timeout counted only running time this failed with "timed out after 5 s
# waiting for ... from dem-0".
source "$(dirname "$0")/common.sh"
sed 's/coupling { scheme: SERIAL }/coupling { scheme: SERIAL step_timeout: 2 }/' "$SCENARIO" > "$WORK/scenario.pbtxt"
grep -q "step_timeout: 2" "$WORK/scenario.pbtxt" || fail "could not set the step timeout"
# Its own process group (setsid execs in place: $! is the group's leader), so that the test
# can stop the run without stopping itself.
setsid "$PDSIM" run "$WORK/scenario.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 &
orchestrator=$!
for rows in 2 5; do
  wait_rows "$WORK/run/windows.csv" $rows 90
  kill -STOP -- -$orchestrator
  sleep 5
  kill -CONT -- -$orchestrator
  echo "stopped the run's process group for 5 s after window $rows"
done
rc=0; wait $orchestrator || rc=$?
cat "$WORK/run.log"
! grep -q "timed out" "$WORK/run.log" || fail "a wait counted the time its own process was stopped"
[ $rc -eq 0 ] || fail "pdsim exited $rc after its process group was stopped and continued"
[ "$(($(wc -l < "$WORK/run/windows.csv") - 1))" -eq 10 ] || fail "not all 10 windows were run"
echo PASS
