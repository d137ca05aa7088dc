# Issue 6's "same response and damping ratio within 1%": scenarios/mbdyn/sdof-damper.pbtxt (the
# primary in MBDyn, LOOSE) against scenarios/mbdyn/sdof-reference.pbtxt (the built-in sdof), both
# under amplitude control at 1 g RMS swept over 19, 20, 21 Hz (services/control): the controlled
# RMS at each point and the identified damping (SDOF fit, half-power) agree within 1%. The MBDyn
# side reports no strain energy, so the energy ratio is not compared.
source "$(dirname "$0")/common.sh"
control='control { periods_per_window: 1 amplitude_control { level { values: [1] unit: G } tolerance: 0.01 steady_tolerance: 0.01 steady_windows: 2 max_windows: 60 } sweep { list { hz: [19, 20, 21] } } }'
controlled() { sed -e "s|^control { periods_per_window: 1 }|$control|" -e 's/ time_series: true//' "$1" > "$2"; grep -q amplitude_control "$2" || fail "could not add the control to $2"; }
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/sdof.mbd"
scenario_copy "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" "$WORK/mbdyn-plain.pbtxt" "$WORK/sdof.mbd"
controlled "$WORK/mbdyn-plain.pbtxt" "$WORK/mbdyn.pbtxt"
controlled "$SRC/scenarios/mbdyn/sdof-reference.pbtxt" "$WORK/sdof.pbtxt"
"$PDSIM" run "$WORK/sdof.pbtxt" --out "$WORK/sdof" > "$WORK/sdof.log" 2>&1 || { cat "$WORK/sdof.log"; fail "the sdof run failed"; }
"$PDSIM" run "$WORK/mbdyn.pbtxt" --out "$WORK/mbdyn" > "$WORK/mbdyn.log" 2>&1 || { cat "$WORK/mbdyn.log"; fail "the MBDyn run failed"; }
no_mbdyn_left "$WORK/sdof.mbd"
python3 - "$WORK/sdof/summary.json" "$WORK/mbdyn/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
bad = 0
def check(what, x, y, tol=0.01):
    global bad
    r = (y - x) / x
    print(f"{what:28s} sdof {x:.6g}  mbdyn {y:.6g}  rel {r:+.2e}")
    if abs(r) > tol: bad += 1
for p, q in zip(a["point"], b["point"]):
    check(f'rms at {p["frequency"]:g} Hz', p["responseRms"], q["responseRms"])
    check(f'amplitude at {p["frequency"]:g} Hz', p["excitationAmplitude"], q["excitationAmplitude"])
ia, ib = a["identification"], b["identification"]
check("fit damping ratio", ia["fitDampingRatio"], ib["fitDampingRatio"])
check("fit natural frequency", ia["fitNaturalFrequency"], ib["fitNaturalFrequency"])
if ia["halfPowerDampingRatio"] > 0: check("half-power damping ratio", ia["halfPowerDampingRatio"], ib["halfPowerDampingRatio"])
assert len(a["point"]) == len(b["point"]) == 3, "3 points each"
assert a["completed"] and b["completed"], (a["stoppedBecause"], b["stoppedBecause"])
sys.exit(1 if bad else 0)
PY
echo PASS
