#!/bin/bash
# Per-kernel time split and DRAM traffic of the CUDA step, graph nodes one by one (Nsight Compute):
#   bash bench/profile_cuda.sh OUT [N ...]      (after tests/gpu/run_on_device.sh built build-gpu,
#                                                or PDSIM_PROFILE_BENCH=a carried pdsim-bench-cuda)
# prints, per N, each kernel's mean duration, share and DRAM bytes (read + write) per particle over a
# window of steps after warm-up, and the measured traffic per particle-step (graphs: one force
# launch a step), the figure docs/PERFORMANCE.md's traffic model predicts.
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
  "$ncu" --metrics gpu__time_duration.sum,dram__bytes_read.sum,dram__bytes_write.sum \
    --launch-skip ${PDSIM_PROFILE_SKIP:-40000} --launch-count 500 --clock-control none --cache-control none \
    --csv --print-units base "${PDSIM_PROFILE_BENCH:-build-gpu/bench/pdsim-bench-cuda}" --particles "$n" --steps 4000 --batch 0x0 \
    > "$out/ncu-$n.csv" 2> "$out/ncu-$n.err" || { echo "profile: ncu failed for N=$n"; tail -5 "$out/ncu-$n.err"; continue; }
  echo "## N=$n: kernel durations and DRAM traffic (ncu, $(grep -c gpu__time_duration "$out/ncu-$n.csv") launches)"
  python3 - "$out/ncu-$n.csv" "$n" <<'PY'
import csv, re, sys, collections
lines = [l for l in open(sys.argv[1]) if l.startswith('"')]
n = int(sys.argv[2])
launch = collections.defaultdict(dict)  # launch ID -> {"name", metric: value}
for r in csv.DictReader(lines):
    # "void pdsim::cuda::(anonymous namespace)::forces_kernel<float>(...)": the last identifier
    # before the template arguments or the parameter list
    full = r["Kernel Name"].replace("(anonymous namespace)", "anon").replace("<unnamed>", "anon")
    launch[r["ID"]]["name"] = re.split(r"[<(]", full)[0].split("::")[-1].replace("void ", "")
    launch[r["ID"]][r["Metric Name"]] = float(r["Metric Value"].replace(",", ""))
time, dram, count = collections.Counter(), collections.Counter(), collections.Counter()
for m in launch.values():
    time[m["name"]] += m.get("gpu__time_duration.sum", 0)
    dram[m["name"]] += m.get("dram__bytes_read.sum", 0) + m.get("dram__bytes_write.sum", 0)
    count[m["name"]] += 1
grand = sum(time.values())
print("  time  launches    us each  DRAM B/particle each  kernel")
for name, t in time.most_common():
    print("%6.1f%%  %6d x %9.2f us  %10.1f  %s" % (100 * t / grand, count[name], t / count[name] / 1000,
                                                  dram[name] / count[name] / n, name))
# One force launch per step on graphs: the window's steps are its force launches.
steps = count.get("forces_kernel", 0)
if steps:
    total = sum(dram.values())
    print("DRAM traffic: %.0f B per particle-step over %d steps; %.0f GB/s while the kernels ran"
          % (total / steps / n, steps, total / grand))
PY
done
