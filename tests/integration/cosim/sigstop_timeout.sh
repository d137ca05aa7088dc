# (c) SIGSTOP of the particle-solver service: the structure's step timeout fires, naming the
# peer and the step, and pdsim exits non-zero. The timeout is set under the 1 s liveliness
# lease (0.5 s), so that it is the timeout and not the lost liveliness that ends the wait.
source "$(dirname "$0")/common.sh"
sed 's/coupling { scheme: SERIAL }/coupling { scheme: SERIAL step_timeout: 0.5 }/' "$SCENARIO" > "$WORK/scenario.pbtxt"
grep -q "step_timeout: 0.5" "$WORK/scenario.pbtxt" || fail "could not set the step timeout"
"$PDSIM" run "$WORK/scenario.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 &
orchestrator=$!
dem=$(child_pid "$WORK/run.log" dem-0)
wait_rows "$WORK/run/windows.csv" 1 60
kill -STOP "$dem"
rc=0; wait $orchestrator || rc=$?
cat "$WORK/run.log"
[ $rc -ne 0 ] || fail "pdsim exited 0"
grep -Eq "timed out after 0\.[0-9]+ s waiting for Wrench step [0-9]+ from dem-0" "$WORK/run.log" \
  || fail "no step-timeout message naming dem-0 and the step"
! kill -0 "$dem" 2>/dev/null || fail "the stopped dem-0 was left behind"
echo PASS
