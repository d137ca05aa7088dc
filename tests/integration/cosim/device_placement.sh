# Device placement (docs/cosim.md "Devices") on CPU particle solvers: four cases over
# --devices 0,1 (two at once, one per device). Checks: the first two cases take devices 0 and 1,
# every case's particle solver was given CUDA_VISIBLE_DEVICES=<its device> (its own log line and
# what it reported into summary.json), no device ran two cases at once, summary.json and
# report.md name the devices; under the orchestrator's own CUDA_VISIBLE_DEVICES an index means
# that list's entry. Bad device lists exit 2, name the flag or field, the value and the fix, and
# start nothing.
source "$(dirname "$0")/common.sh"

S=$WORK/scenario.pbtxt
friction_study "$S" 3

refused twice "pdsim run: --devices 0,0: device 0 is named twice; name each device once, e.g. --devices 0,1" \
    "$PDSIM" run "$S" --out "$WORK/bad" --devices 0,0
refused negative "pdsim run: --devices 0,-1: device -1 is negative: CUDA numbers its devices from 0" \
    "$PDSIM" run "$S" --out "$WORK/bad" --devices 0,-1
refused text "--devices 0,x: \`x\` is not a device index" "$PDSIM" run "$S" --out "$WORK/bad" --devices 0,x
refused beyond "pdsim run: --devices 0,2: there is no device 2: " \
    env CUDA_VISIBLE_DEVICES=5,7 "$PDSIM" run "$S" --out "$WORK/bad" --devices 0,2
grep -qF "2 device(s)" "$WORK/beyond.log" && grep -qF "(0-1); give indices below 2, e.g. --devices 0,1" "$WORK/beyond.log" ||
  fail "beyond: the message does not say which devices there are"
sed 's/^control { /control { devices: [1, -1] /' "$S" > "$WORK/bad-field.pbtxt"
refused field "field \`control.devices[1]\` = -1: device -1 is negative" "$PDSIM" run "$WORK/bad-field.pbtxt" --out "$WORK/bad"
[ ! -e "$WORK/bad" ] || fail "a refused run created its directory"

"$PDSIM" run "$S" --out "$WORK/run" --devices 0,1 --backend cpu > "$WORK/run.log" 2>&1 || { cat "$WORK/run.log"; fail "pdsim run failed"; }
grep -v "QoS" "$WORK/run.log" | grep -v "\] window "
grep -q "^run .* 4 case(s), 2 at once" "$WORK/run.log" || fail "not one case per device at once"
python3 - "$WORK/run.log" "$WORK/run/summary.json" <<'PY' || fail "placement"
import json, re, sys
log = open(sys.argv[1]).read().splitlines()
s = json.load(open(sys.argv[2]))
assert s["devices"] == [0, 1], s.get("devices")
placed = {c["caseIndex"]: c["device"] for c in s["cases"]}
assert placed[0] == 0 and placed[1] == 1, placed            # the first cases in list order
assert set(placed.values()) == {0, 1}, placed
for c in s["cases"]:
    k, d = c["caseIndex"], c["device"]
    assert c["completed"], c
    assert c["demBackend"] == "cpu" and c["demVisibleDevices"] == str(d), c   # what the solver got
    said = [l for l in log if re.search(rf"dem-0 case {k}: backend cpu; CUDA_VISIBLE_DEVICES=(\d+) is not used", l)]
    assert len(said) == 1 and said[0].endswith(f"CUDA_VISIBLE_DEVICES={d} is not used by the CPU backend"), said
# One case per device at a time: a case starts on a device only after the case before it there
# printed its results (its services have stopped by then).
busy = {}
for i, l in enumerate(log):
    m = re.match(r"\[case (\d+)\] started dem-0 \(pid \d+\) on device (\d+) \(CUDA_VISIBLE_DEVICES=(\d+)\)", l)
    if m:
        k, d = int(m[1]), int(m[2])
        assert d == placed[k] and m[3] == str(d), l
        assert busy.get(d) is None, f"line {i}: case {k} started on device {d} while case {busy[d]} ran there"
        busy[d] = k
    m = re.match(r"\[case (\d+)\] point 0:", l)
    if m:
        k = int(m[1]); busy[placed[k]] = None
print("cases on devices:", placed)
PY
grep -q "particle solvers placed on device(s) 0, 1" "$WORK/run/report.md" || fail "report.md does not name the devices"
grep -q "Particle solver: cpu, device 1 (CUDA_VISIBLE_DEVICES=1)" "$WORK/run/report.md" || fail "report.md lacks a case's device"

# Under a batch system's allocation (the orchestrator's own CUDA_VISIBLE_DEVICES), device 1 is
# the list's second entry.
sed -e 's/values: \[0.1, 0.2, 0.3, 0.4\]/values: [0.3]/' -e 's/windows: 3/windows: 1/' "$S" > "$WORK/one.pbtxt"
CUDA_VISIBLE_DEVICES=GPU-aaaa,GPU-bbbb "$PDSIM" run "$WORK/one.pbtxt" --out "$WORK/one" --devices 1 --backend cpu \
    > "$WORK/one.log" 2>&1 || { cat "$WORK/one.log"; fail "the run under CUDA_VISIBLE_DEVICES failed"; }
grep "started dem-0\|dem-0 case" "$WORK/one.log"
grep -q "started dem-0 (pid [0-9]*) on device 1 (CUDA_VISIBLE_DEVICES=GPU-bbbb)" "$WORK/one.log" || fail "device 1 was not GPU-bbbb"
grep -q '"demVisibleDevices": "GPU-bbbb"' "$WORK/one/summary.json" || fail "the solver did not report GPU-bbbb"
echo PASS
