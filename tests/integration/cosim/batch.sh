# Batches (docs/cosim.md "Batches"): four cases with --batch 3 run cases 0-2 in one particle
# solver process (its scenes advanced together) and case 3 alone. Every case's summary equals
# the unbatched run's on every field, exactly (on the CPU a batch runs its scenes in turn: the
# same arithmetic); the console names the shared process once per case and the solver says whom
# it is batched with. Bad --batch values and a batch with an EXTERNAL particle solver exit 2,
# name the flag or field, the value and the fix, and start nothing.
source "$(dirname "$0")/common.sh"

S=$WORK/scenario.pbtxt
friction_study "$S" 2

refused zero "pdsim: --batch 0: give the number of cases one particle solver hosts, a whole number >= 1 (e.g. --batch 4; 1: each case its own)" \
    "$PDSIM" run "$S" --out "$WORK/bad" --batch 0
refused text "pdsim: --batch two: give the number of cases" "$PDSIM" run "$S" --out "$WORK/bad" --batch two
sed -e 's/^control { /control { batch_cases: 4 /' "$S" > "$WORK/external.pbtxt"
printf 'services { dem { mode: EXTERNAL } }\n' >> "$WORK/external.pbtxt"
grep -q "batch_cases: 4" "$WORK/external.pbtxt" || fail "the external scenario was not made"
refused external "field \`control.batch_cases\` = 4: a batch is one particle solver process that this run starts, and services.dem.mode is EXTERNAL; give batch_cases: 0, or mode LOCAL" \
    "$PDSIM" run "$WORK/external.pbtxt" --out "$WORK/bad"
[ ! -e "$WORK/bad" ] || fail "a refused run created its directory"

"$PDSIM" run "$S" --out "$WORK/alone" --backend cpu --batch 1 > "$WORK/alone.log" 2>&1 || { cat "$WORK/alone.log"; fail "unbatched run failed"; }
"$PDSIM" run "$S" --out "$WORK/batched" --backend cpu --batch 3 > "$WORK/batched.log" 2>&1 || { cat "$WORK/batched.log"; fail "batched run failed"; }
grep -v "QoS" "$WORK/batched.log" | grep -v "\] window "
grep -q "^run .* 4 case(s) in 2 batches of up to 3, 2 at once" "$WORK/batched.log" || fail "the run does not say its batches"
for c in 000 001 002 003; do
  "$COMPARE" "$WORK/alone/cases/$c/summary.json" "$WORK/batched/cases/$c/summary.json" 0 || fail "case $c differs batched"
done
python3 - "$WORK/batched.log" <<'PY' || fail "the batch's processes"
import re, sys
log = open(sys.argv[1]).read().splitlines()
pids = {}
for l in log:
    m = re.match(r"\[case (\d+)\] (started|shares) dem-0 \(pid (\d+)\)(?: for cases ([0-9]+(?:,[0-9]+)*))?", l)
    if m:
        pids[int(m.group(1))] = (m.group(2), int(m.group(3)), m.group(4))
assert sorted(pids) == [0, 1, 2, 3], pids
shared = {pids[k][1] for k in (0, 1, 2)}
assert len(shared) == 1 and all(pids[k][2] == "0,1,2" for k in (0, 1, 2)), pids
assert sorted(pids[k][0] for k in (0, 1, 2)) == ["shares", "shares", "started"], pids
assert pids[3][1] not in shared and pids[3][2] is None, pids          # case 3 alone
for k, others in ((0, "cases 1, 2"), (1, "cases 0, 2"), (2, "cases 0, 1")):
    said = [l for l in log if re.search(rf"dem-0 case {k}: backend cpu; batched with {others} \(cpu: 3 scenes advanced together\)", l)]
    assert len(said) == 1, (k, said)
PY
echo PASS
