# A bad scenario: exit 2 naming the field path and the fix, and nothing is started or written.
source "$(dirname "$0")/common.sh"
sed 's/mass: 2$/mass: -2/' "$SCENARIO" > "$WORK/bad.pbtxt"
rc=0; "$PDSIM" run "$WORK/bad.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 || rc=$?
cat "$WORK/run.log"
[ $rc -eq 2 ] || fail "exit $rc, expected 2"
grep -q "structure.sdof.mass" "$WORK/run.log" || fail "the field path is not named"
! grep -q "started" "$WORK/run.log" || fail "a service was started"
[ ! -e "$WORK/run" ] || fail "the run directory was created"
echo PASS
