#!/usr/bin/env bash
# The bench tools refuse a bad flag value with the flag, the value and what to give, and exit 2
# (before any build, run or install check).
#   bench_flags.sh SOURCE_DIR [PDSIM_BENCH_CUDA]
set -uo pipefail
src=${1:?usage: bench_flags.sh SOURCE_DIR [PDSIM_BENCH_CUDA]}
fails=0
expect() {  # MESSAGE CMD...: CMD exits 2 and its stderr holds MESSAGE
  local want=$1; shift
  local err rc
  err=$("$@" 2>&1 >/dev/null); rc=$?
  if [ "$rc" != 2 ] || [[ "$err" != *"$want"* ]]; then
    echo "FAIL: $* -> exit $rc, stderr: $err (wanted exit 2 and: $want)"; fails=$((fails + 1))
  else
    echo "ok: $* -> $err"
  fi
}
lig=$src/bench/run_cpu_vs_liggghts.sh
expect "-t 'two' is not a positive whole number (threads of pdsim's second run, e.g. -t 16)" bash "$lig" -t two
expect "-t 1: the second pdsim run needs 2 threads or more" bash "$lig" -t 1
expect "-p '0' is not a positive whole number (MPI processes of LIGGGHTS' second run, e.g. -p 16)" bash "$lig" -p 0
if [ -n "${2:-}" ]; then
  expect "--warmup '-5': give the untimed steps as a whole number >= 0" "$2" --warmup -5
  expect "--warmup '4k': give the untimed steps as a whole number >= 0" "$2" --warmup 4k
else
  echo "pdsim-bench-cuda not built (no CUDA toolkit): its --warmup check is not run"
fi
exit $((fails > 0))
