#!/usr/bin/env bash
# The exchange interval's error on the gear pair (docs/gear.md, Exchange interval): the pair of
# scenarios/gear-pair-short.pbtxt at friction 0.3, 10 windows of 8 mesh periods (8 steady),
# run in one process (pdsim-coupled, no DDS) at each DEM_STEPS per exchange and packing SEED,
# each with the scenario's own case without particles. Prints and writes OUT/exchange_study.md:
# exchanges per mesh period, DEM steps per exchange, the DTE and mesh force reductions, the
# particles' dissipation (W) and the balance residual against it, and the CPU time of each run.
#
#   bench/gear/exchange_study.sh [--build DIR] [--out DIR] [--steps "75 18 4 1"] [--seeds "1 2"]
#
# The defaults are the table's: 8 runs of two cases, about 10 s of CPU per case on one core.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build" out=gear-exchange-study steps="75 18 4 1" seeds="1 2"
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --steps) steps="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "exchange_study.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
coupled="$build/services/coupling/pdsim-coupled"  # not installed in bin/
[ -x "$coupled" ] || { echo "exchange_study.sh: $coupled is missing; build pdsim-coupled first" >&2; exit 2; }
for n in $steps $seeds; do
  case "$n" in ''|*[!0-9]*) echo "exchange_study.sh: \`$n\` is not a whole number > 0" >&2; exit 2 ;; esac
  [ "$n" -gt 0 ] || { echo "exchange_study.sh: \`$n\` is not a whole number > 0" >&2; exit 2; }
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
} | tee "$out/machine.txt"

for seed in $seeds; do
  for n in $steps; do
    run="$out/steps$n-seed$seed"
    mkdir -p "$run"
    # The short pair at friction 0.3 only, 10 windows, the seeds and the exchange interval set.
    sed -e 's/values: \[0.1, 0.3\]/values: [0.3]/' -e 's/windows: 4/windows: 10/' \
        -e 's/duration: 0.048/duration: 0.12/' \
        -e "s/seed: 1 }/seed: $seed }/" -e "s/seed: 101 }/seed: $((100 + seed)) }/" \
        "$root/scenarios/gear-pair-short.pbtxt" > "$run/scenario.pbtxt"
    echo "coupling { dem_steps_per_exchange: $n }" >> "$run/scenario.pbtxt"
    echo "steps per exchange $n, seed $seed ..."
    start=$(date +%s%N)
    "$coupled" "$run/scenario.pbtxt" --out "$run/results" > "$run/log.txt" 2>&1 ||
      { echo "exchange_study.sh: the run failed; see $run/log.txt" >&2; exit 1; }
    echo $((($(date +%s%N) - start) / 1000000)) > "$run/wall_ms.txt"
  done
done

python3 - "$out" $seeds -- $steps <<'PY' | tee "$out/exchange_study.md"
import json, sys
out = sys.argv[1]
split = sys.argv.index("--")
seeds, steps = sys.argv[2:split], sys.argv[split + 1:]
losses = ["particle_normal_damping", "particle_tangential_damping", "particle_sliding_friction",
          "particle_rolling"]
print("| exchanges per mesh period | DEM steps per exchange | DTE reduction | mesh force reduction "
      "| particles' dissipation (W) | balance residual / particles' dissipation | wall (s) |")
print("|---|---|---|---|---|---|---|")
for n in steps:
    cols = [[] for _ in range(5)]
    per_mesh = ""
    for seed in seeds:
        run = f"{out}/steps{n}-seed{seed}"
        summary = json.load(open(f"{run}/results/summary.json"))
        case = next(c for c in summary["cases"] if not c.get("baseline"))
        energy = {e["name"]: e.get("value", 0) for e in case.get("energy", [])}
        steady = case["steadyTime"]
        dissipated = sum(energy.get(k, 0) for k in losses)
        red = {r["name"]: r.get("percent", 0) for r in case.get("reduction", [])}
        per_mesh = f"{1 / case['gear']['meshFrequency'] / case['exchangeInterval']:.4g}"
        cols[0].append(f"{red.get('dte', 0):.2f}%")
        cols[1].append(f"{red.get('mesh_force', 0):.2f}%")
        cols[2].append(f"{dissipated / steady:.3f}")
        cols[3].append(f"{100 * energy.get('balance_residual', 0) / dissipated:.1f}%" if dissipated else "—")
        cols[4].append(f"{int(open(f'{run}/wall_ms.txt').read()) / 1000:.0f}")
    print(f"| {per_mesh} | {n} | " + " | ".join(", ".join(c) for c in cols) + " |")
PY
