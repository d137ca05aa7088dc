#!/usr/bin/env bash
# Multi-GPU sweeps (docs/PERFORMANCE.md "Multi-GPU sweeps"): one sweep of CASES
# independent cases run by `pdsim run --devices 0-(G-1)` for each G in GPUS, one particle solver
# per GPU at a time (PER_GPU at once with --per-gpu). Prints and writes OUT/multi_gpu_sweep.md
# and .csv: wall time, speedup and scaling efficiency against the smallest G, cases per hour per
# GPU and DEM particle-steps per second per GPU (mean and lowest over the GPUs), and how many
# cases each GPU ran (the placement).
#
#   bench/multi_gpu_sweep.sh [--build DIR] [--out DIR] [--gpus "1 2 4 8"] [--cases 16]
#                            [--case pmb|saeki] [--particles N] [--windows W] [--settle S]
#                            [--per-gpu K] [--backend cuda|cpu|auto]
#
# Cases: a FRICTION study of CASES values (0.1, 0.125, ...) at a fixed excitation and W windows
# of one period each, so every case does the same number of steps. `pmb`: the PMB cylinder
# (scenarios/pmb-cylinder.pbtxt, 1000 balls, 15 Hz) on the `prescribed` structure; `saeki`: the
# Saeki-style box on its SDOF (scenarios/saeki-horizontal-short.pbtxt, 60 balls, 20 Hz, force
# amplitude fixed instead of amplitude control). Defaults: pmb, 16 cases, 2 windows, 0.1 s
# settling, GPUS "1 2 4 8" (those beyond the cards found are skipped), --backend cuda.
# A dry run without GPUs: --backend cpu --gpus "1 2" --cases 4 --windows 1 (the CPU backend
# ignores its device; the numbers then say nothing about GPUs, only that the script works).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
build="$root/build" out=multi-gpu-sweep gpus="1 2 4 8" cases=16 case=pmb particles="" windows=2 settle=0.1
per_gpu=1 backend=cuda
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --gpus) gpus="$2"; shift 2 ;;
    --cases) cases="$2"; shift 2 ;;
    --case) case="$2"; shift 2 ;;
    --particles) particles="$2"; shift 2 ;;
    --windows) windows="$2"; shift 2 ;;
    --settle) settle="$2"; shift 2 ;;
    --per-gpu) per_gpu="$2"; shift 2 ;;
    --backend) backend="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    *) echo "multi_gpu_sweep.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
pdsim="$build/bin/pdsim"
[ -x "$pdsim" ] && [ -x "$build/bin/pdsim-dem-serve" ] && [ -x "$build/bin/pdsim-adapter" ] ||
  { echo "multi_gpu_sweep.sh: $build/bin lacks pdsim, pdsim-dem-serve or pdsim-adapter; build them first" >&2; exit 2; }
mkdir -p "$out"
out="$(cd "$out" && pwd)"

found=0
if command -v nvidia-smi > /dev/null && nvidia-smi -L > "$out/gpus.txt" 2>/dev/null; then found=$(grep -c "^GPU " "$out/gpus.txt" || true); fi
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "gpus found: $found"
  if [ "$found" -gt 0 ]; then cat "$out/gpus.txt"; fi
  echo "backend $backend, case $case, $cases cases, $windows window(s), settle $settle s, $per_gpu case(s) per GPU at once"
} | tee "$out/machine.txt"

# The sweep's scenario: the chosen case with a FRICTION study of $cases values and fixed windows.
python3 - "$root" "$case" "$cases" "$windows" "$settle" "$per_gpu" "$particles" > "$out/scenario.pbtxt" <<'PY'
import re, sys
root, case, cases, windows, settle, per_gpu, particles = sys.argv[1:8]
values = ", ".join(f"{0.1 + 0.025 * i:.4g}" for i in range(int(cases)))
control = f"control {{ periods_per_window: 1 windows: {windows} study {{ parameter: FRICTION values: [{values}] }} }}"
if case == "pmb":
    scene = open(f"{root}/scenarios/pmb-cylinder.pbtxt").read()
    scene = "\n".join(l for l in scene.splitlines() if not l.startswith(("#", "name:", "outputs", "duration")))
    scene = scene.replace("probes: [0, 500]", "")
    text = f'name: "multi-gpu-pmb"\nscene {{\n  name: "multi-gpu-pmb"\n{scene}\n  duration: 1\n}}\n' \
           f"structure {{ prescribed {{}} }}\ncoupling {{ scheme: SERIAL }}\n{control}\n"
elif case == "saeki":
    text = open(f"{root}/scenarios/saeki-horizontal-short.pbtxt").read()
    text = re.sub(r"\ncontrol \{.*?\n\}\n", "\n" + control + "\n", text, flags=re.S)   # no amplitude control
    text = re.sub(r'\noutputs \{[^}]*\}', "", text).replace('name: "saeki-horizontal-short"', 'name: "multi-gpu-saeki"')
else:
    sys.exit(f"--case {case}: use pmb or saeki")
text = re.sub(r"settle_time: [0-9.e-]+", f"settle_time: {settle}", text)
if particles:
    text = re.sub(r"count: \d+", f"count: {particles}", text)
print(f"# Made by bench/multi_gpu_sweep.sh from scenarios/ ({case}): {cases} cases of a FRICTION study, "
      f"{windows} fixed window(s), no amplitude control.\n" + text)
PY

csv="$out/multi_gpu_sweep.csv"
echo "gpus,cases,concurrent,wall_s,speedup,efficiency,cases_per_hour_per_gpu,psteps_per_s_per_gpu_mean,psteps_per_s_per_gpu_min,cases_per_gpu,busy_per_gpu" > "$csv"
for g in $gpus; do
  if [ "$backend" != cpu ] && [ "$g" -gt "$found" ]; then
    echo "skipped $g GPU(s): $found found" | tee -a "$out/machine.txt"
    continue
  fi
  run="$out/g$g"
  rm -rf "$run"
  sed "s/^control { /control { concurrent_cases: $((g * per_gpu)) /" "$out/scenario.pbtxt" > "$out/scenario-g$g.pbtxt"
  smi=""
  if [ "$found" -gt 0 ]; then  # GPU utilisation twice a second while the sweep runs
    nvidia-smi --query-gpu=index,utilization.gpu,memory.used --format=csv,noheader,nounits -lms 500 > "$out/g$g-smi.csv" 2>/dev/null &
    smi=$!
  fi
  echo "== $g GPU(s): pdsim run --devices 0-$((g - 1)) --backend $backend"
  start=$(date +%s.%N)
  "$pdsim" run "$out/scenario-g$g.pbtxt" --out "$run" --devices "0-$((g - 1))" --backend "$backend" > "$out/g$g.log" 2>&1 ||
    { [ -n "$smi" ] && kill "$smi"; tail -20 "$out/g$g.log"; echo "multi_gpu_sweep.sh: the $g-GPU sweep failed (log $out/g$g.log)" >&2; exit 1; }
  end=$(date +%s.%N)
  [ -n "$smi" ] && kill "$smi" 2>/dev/null || true
  grep -E "^(run |devices |done:)" "$out/g$g.log" || true
  # Per GPU: its cases, their DEM particle-steps (particles x exchanges x steps per exchange,
  # settling not counted) and how long it had a case (the sum of its cases' wall times).
  python3 - "$run/summary.json" "$g" "$per_gpu" "$(awk "BEGIN { print $end - $start }")" "$csv" <<'PY'
import csv, json, sys
summary, g, per_gpu, process_wall, table = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
s = json.load(open(summary))
wall = s["wallTime"]
assert s.get("devices") == list(range(g)), f"placed on {s.get('devices')}, expected 0-{g - 1}"
per = {d: {"cases": 0, "psteps": 0.0, "busy": 0.0} for d in range(g)}
for c in s["cases"]:
    assert c["completed"], f'case {c["caseIndex"]} failed: {c.get("stoppedBecause")}'
    d = per[c["device"]]
    d["cases"] += 1
    d["psteps"] += int(c["particles"]) * int(c["exchanges"]) * c["demStepsPerExchange"]
    d["busy"] += c["wallTime"]
earlier = list(csv.DictReader(open(table)))  # the baseline is the first (smallest) G run
g0, t0 = (int(earlier[0]["gpus"]), float(earlier[0]["wall_s"])) if earlier else (g, wall)
speedup = t0 / wall
eff = speedup * g0 / g
rates = [d["psteps"] / wall for d in per.values()]
line = [g, len(s["cases"]), g * per_gpu, f"{wall:.2f}", f"{speedup:.3f}", f"{eff:.3f}",
        f"{len(s['cases']) / wall * 3600 / g:.1f}", f"{sum(rates) / g:.4g}", f"{min(rates):.4g}",
        " ".join(str(per[d]["cases"]) for d in range(g)), " ".join(f'{per[d]["busy"] / wall:.2f}' for d in range(g))]
open(table, "a").write(",".join(map(str, line)) + "\n")
backend = {c.get("demBackend", "?") for c in s["cases"]}
print(f"{g} GPU(s): {wall:.1f} s wall (process {process_wall:.1f} s), speedup {speedup:.2f}, efficiency {eff:.2f}, "
      f"cases per GPU {line[9]}, particle backend {','.join(sorted(backend))}")
PY
done

# The table, for docs/PERFORMANCE.md.
python3 - "$csv" "$out/machine.txt" > "$out/multi_gpu_sweep.md" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("```\n" + open(sys.argv[2]).read().rstrip() + "\n```\n")
print("| GPUs | cases | at once | wall (s) | speedup | efficiency | cases/h per GPU | particle-steps/s per GPU (mean / lowest) | cases per GPU | busy per GPU |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['gpus']} | {r['cases']} | {r['concurrent']} | {r['wall_s']} | {r['speedup']} | {r['efficiency']} | "
          f"{r['cases_per_hour_per_gpu']} | {r['psteps_per_s_per_gpu_mean']} / {r['psteps_per_s_per_gpu_min']} | "
          f"{r['cases_per_gpu']} | {r['busy_per_gpu']} |")
PY
cat "$out/multi_gpu_sweep.md"
echo "wrote $csv and $out/multi_gpu_sweep.md"
