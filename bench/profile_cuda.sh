#!/bin/bash
# Per-kernel time split of the CUDA step, graph nodes one by one (Nsight Compute, one metric):
#   bash bench/profile_cuda.sh OUT [N ...]      (after tests/gpu/run_on_device.sh built build-gpu)
# prints, per N, each kernel's mean duration and share over a window of steps after warm-up.
set -uo pipefail
out=${1:?usage: profile_cuda.sh OUT [N ...]}; shift
sizes=${*:-10000 1000000}
ncu=$(command -v ncu || ls /usr/local/cuda/bin/ncu 2>/dev/null | head -1)
if [ -z "$ncu" ]; then echo "profile: ncu not found (no Nsight Compute on this machine)"; exit 0; fi
mkdir -p "$out"
for n in $sizes; do
  # Skip the settling and warm-up launches (6 kernels per step on graphs: run with
  # PDSIM_CUDA_PERSISTENT=0, or a small scene is one kernel per piece), then time 500 kernels.
  # The card's own clocks and warm caches: ncu's defaults (base clocks, caches flushed before
  # each kernel) put the kernels of a 10^4 step at about 3x their time (docs/PERFORMANCE.md).
  "$ncu" --metrics gpu__time_duration.sum --launch-skip ${PDSIM_PROFILE_SKIP:-40000} --launch-count 500 \
    --clock-control none --cache-control none \
    --csv --print-units base build-gpu/bench/pdsim-bench-cuda --particles "$n" --steps 4000 --batch 0x0 \
    > "$out/ncu-$n.csv" 2> "$out/ncu-$n.err" || { echo "profile: ncu failed for N=$n"; tail -5 "$out/ncu-$n.err"; continue; }
  echo "## N=$n: kernel durations (ncu, $(grep -c gpu__time_duration "$out/ncu-$n.csv") launches)"
  python3 - "$out/ncu-$n.csv" <<'PY'
import csv, re, sys, collections
lines = [l for l in open(sys.argv[1]) if l.startswith('"')]
total, count = collections.Counter(), collections.Counter()
for r in csv.DictReader(lines):
    if r.get("Metric Name") != "gpu__time_duration.sum":
        continue
    # "void pdsim::cuda::(anonymous namespace)::forces_kernel<float>(...)": the last identifier
    # before the template arguments or the parameter list
    full = r["Kernel Name"].replace("(anonymous namespace)", "anon")
    name = re.split(r"[<(]", full)[0].split("::")[-1].replace("void ", "")
    total[name] += float(r["Metric Value"].replace(",", "")); count[name] += 1
grand = sum(total.values())
for name, t in total.most_common():
    print("%6.1f%%  %6d x %9.2f us  %s" % (100 * t / grand, count[name], t / count[name] / 1000, name))
PY
done
