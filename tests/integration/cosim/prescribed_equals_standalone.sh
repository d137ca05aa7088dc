# (g) scenarios/prescribed-cylinder.pbtxt over DDS (`pdsim run`, structure `prescribed`) equals
# the standalone `pdsim-dem run` of its scene block over the same 3 periods (120000 DEM steps):
# * dissipation by mechanism and wall work (DEM ledger), summed over the windows, to 1e-12
#   relative. Why that can hold: with structure `prescribed` the DEM service follows the scene's
#   own PrescribedMotion (DemSide::follow_scene_motion), not the Hermite interpolation between
#   exchanges, and both settle with settle_packing and take no extra step after it, so both
#   particle solvers do the same arithmetic; only the window sums reorder the additions.
# * the mean wrench, as the structure books it: damper_work = sum_k F_k . (x_k+1 - x_k), with
#   F_k the interval-mean wrench of the interval before (serial lag), per window 1 and 2, against the same sum over the standalone's wrench.csv (a row
#   per exchange, printed with %.10g): tolerance 1e-9 of sum |F_k . dx_k| (5e-11 per row from
#   the print, x(t) recomputed with the same libm sin and the same clock accumulation).
#   (The DDS runner records no per-exchange or mean wrench itself: exchanges.csv is not written.)
source "$(dirname "$0")/common.sh"
PDSIM_DEM=$6
SCENARIO=$SRC/scenarios/prescribed-cylinder.pbtxt
awk '/^scene \{/{f=1;next} f&&/^\}/{exit} f' "$SCENARIO" > "$WORK/scene.pbtxt"
[ -s "$WORK/scene.pbtxt" ] || fail "could not cut the scene block out of $SCENARIO"
"$PDSIM_DEM" run "$WORK/scene.pbtxt" --out "$WORK/standalone" --quiet > "$WORK/standalone.log" 2>&1 &
standalone=$!
"$PDSIM" run "$SCENARIO" --out "$WORK/dds" > "$WORK/dds.log" 2>&1 || { cat "$WORK/dds.log"; fail "pdsim run failed"; }
wait $standalone || { cat "$WORK/standalone.log"; fail "pdsim-dem run failed"; }
cat "$WORK/dds.log"
grep -q '"completed": true' "$WORK/dds/summary.json" || fail "summary.json not completed"
python3 - "$WORK" <<'PY' || fail "prescribed over DDS differs from the standalone run"
import csv, json, math, sys
work = sys.argv[1]
sa = json.load(open(work + "/standalone/summary.json"))
dds = json.load(open(work + "/dds/summary.json"))
windows = dds["window"]
if len(windows) != 3 or int(sa["steps"]) != 120000: sys.exit(f"span: {len(windows)} windows, {sa['steps']} steps")
if abs(windows[-1]["tEnd"] - sa["simulated_time"]) > 1e-12: sys.exit("the runs end at different times")
ok = True
def check(name, got, want, tol):
    global ok
    rel = abs(got - want) / max(abs(want), 1e-300)
    print(f"{name:20s} dds {got:.17g}  standalone {want:.17g}  rel {rel:.3g} (tol {tol:g})")
    ok &= rel <= tol
for snake, camel in [("normal_damping", "normalDamping"), ("tangential_damping", "tangentialDamping"),
                     ("sliding_friction", "slidingFriction"), ("wall_work", "wallWork")]:
    got = sum(w["damper"].get(camel, 0) if camel != "wallWork" else w.get(camel, 0) for w in windows)
    check(snake, got, sa["ledger"].get(snake, 0), 1e-12)
# The container's z(t) = A sin(2 pi f t), t_k accumulated by += dt_c as the adapter does. The
# serial structure advances [t_k, t_k+1] with the wrench of step k, the mean over [t_k-1, t_k]
# (wrench.csv row k-1); step 0 has the settled preload, which the standalone run does not
# print, so windows 1 and 2 (steps 1000..2999) are compared.
A, f, h = 0.009, 15.0, 40 * 1.6666666666666667e-06
rows = list(csv.DictReader(open(work + "/standalone/wrench.csv")))
ok &= len(rows) == 3000
z = lambda t: A * math.sin(2 * math.pi * f * t)
times = [0.0]
for _ in range(3000): times.append(times[-1] + h)
for w in (1, 2):
    dws = [float(rows[k - 1]["fz"]) * (z(times[k + 1]) - z(times[k])) for k in range(1000 * w, 1000 * (w + 1))]
    got, want, scale = windows[w]["damperWork"], sum(dws), sum(abs(d) for d in dws)
    rel = abs(got - want) / scale
    print(f"damper_work window {w} dds {got:.17g}  from wrench.csv {want:.17g}  diff/sum|dW| {rel:.3g} (tol 1e-9)")
    ok &= rel <= 1e-9
sys.exit(0 if ok else 1)
PY
echo PASS
