#!/usr/bin/env bash
# Runs benches packed by bench/carry_bench.sh on the GPU machine, one after another on the same
# card, from the repo root:
#   bash bench/run_carried_bench.sh DIR SPEC...     SPEC: NAME or NAME:VAR=VALUE[,VAR=VALUE]
#   bash bench/run_carried_bench.sh .devbench base new:PDSIM_CUDA_DRIFT_IN_FORCES=0 new:PDSIM_CUDA_DRIFT_IN_FORCES=1
# Each SPEC runs NAME with those variables set and BENCH_ARGS (default: float, 10^3 ... 10^6 and
# the batch of 64 x 10^4), ROUNDS times in turn (default 1), each run within BENCH_TIMEOUT s
# (default 100). CLOCK=1 adds a run of each SPEC with the persistent kernel's phase clock at
# 10^3 and 10^4. The card's name comes first: name it by every number.
set -uo pipefail
dir=${1:?usage: run_carried_bench.sh DIR SPEC...}; shift
[ $# -gt 0 ] || { echo "run_carried_bench: no SPEC given (NAME or NAME:VAR=VALUE)" >&2; exit 2; }
[ -f .devdeps/unpack.sh ] && source .devdeps/unpack.sh > /dev/null 2>&1
export LD_LIBRARY_PATH=${LD_LIBRARY_PATH:-}:/usr/local/cuda/lib64
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader
bin=$(mktemp -d)
for spec in "$@"; do
  name=${spec%%:*}
  [ -f "$dir/$name.xz" ] || { echo "run_carried_bench: no $dir/$name.xz (SPEC $spec)" >&2; exit 2; }
  [ -x "$bin/$name" ] || { xz -dc "$dir/$name.xz" > "$bin/$name" && chmod +x "$bin/$name"; }
done
args=${BENCH_ARGS:---precision FLOAT --particles 1000,10000,100000,1000000 --batch 64x10000}
t0=$(date +%s)
run() {  # SPEC, then the bench's arguments
  local spec=$1 name=${1%%:*} vars=; shift
  [ "$spec" != "$name" ] && vars=${spec#*:}
  env ${vars//,/ } timeout "${BENCH_TIMEOUT:-100}" "$bin/$name" "$@" 2>&1 | grep -v "^# PMB"
}
for round in $(seq "${ROUNDS:-1}"); do
  for spec in "$@"; do
    echo "### round $round: $spec ($(( $(date +%s) - t0 )) s)"
    run "$spec" $args
  done
done
if [ "${CLOCK:-0}" = 1 ]; then
  for spec in "$@"; do
    echo "### phase clock: $spec"
    PDSIM_CUDA_PHASE_CLOCK=1 run "$spec" --precision FLOAT --particles 1000,10000 --batch 0x0 | grep "phase clock\|^ *[0-9]"
  done
fi
rm -rf "$bin"
