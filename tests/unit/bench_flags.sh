#!/usr/bin/env bash
# The bench tools refuse a bad flag value with the flag, the value and what to give, and exit 2
# (before any build, run or install check); a scene they cannot build is refused the same way.
#   bench_flags.sh SOURCE_DIR PDSIM_BENCH_CPU PDSIM_SPEED_VS_ERROR [PDSIM_BENCH_CUDA]
set -uo pipefail
usage="usage: bench_flags.sh SOURCE_DIR PDSIM_BENCH_CPU PDSIM_SPEED_VS_ERROR [PDSIM_BENCH_CUDA]"
src=${1:?$usage}
cpu=${2:?$usage}
accuracy=${3:?$usage}
cuda=${4:-}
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
expect "pdsim-bench-cpu: --steps 'x': give the timed steps as a whole number >= 1" "$cpu" --steps x
expect "pdsim-bench-cpu: --steps '0': give the timed steps as a whole number >= 1" "$cpu" --steps 0
expect "pdsim-bench-cpu: --particles (in '1000,,10') '': give each scene's particles as a whole number >= 1" \
  "$cpu" --particles 1000,,10
expect "pdsim-bench-cpu: --resort '-1': give the steps between re-sorts (0: the backend's own) as a whole number >= 0" \
  "$cpu" --resort -1
expect "pdsim-bench-cpu: --tangential 'HERTZ': give COULOMB or MINDLIN" "$cpu" --tangential HERTZ
expect "pdsim-bench-cpu: --warmup needs a value" "$cpu" --warmup
expect "pdsim-bench-cpu: unknown flag --thread" "$cpu" --thread 4
expect "pdsim-bench-cpu: field \`particles[0].count\`: only 0 of 10 particles fit in cavity" "$cpu" --particles 10 --steps 1 --warmup 0
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
expect "pdsim-speed-vs-error: --case spin: use hertz, pmb, rotating or all" "$accuracy" --case spin
expect "pdsim-speed-vs-error: --rotating-beads '2x': give the beads per hole as a whole number >= 1" \
  "$accuracy" --case rotating --rotating-beads 2x
expect "pdsim-speed-vs-error: --rotating-holes '0': give the holes kept as a whole number >= 1" \
  "$accuracy" --case rotating --rotating-holes 0
expect "pdsim-speed-vs-error: --rotating-periods 0: give the window in periods of the vibration, > 0" \
  "$accuracy" --case rotating --rotating-periods 0
expect "pdsim-speed-vs-error: --pmb-models 'HERTZ-MINDLIN,HERTZ': 'HERTZ' is not a model of the PMB sweep; give a comma-separated list of LSD-COULOMB, LSD-MINDLIN, HERTZ-COULOMB, HERTZ-MINDLIN" \
  "$accuracy" --pmb-models HERTZ-MINDLIN,HERTZ
expect "has 8 holes; give 1 to 8" "$accuracy" --case rotating --rotating-holes 9 --out "$scratch/holes"
[ ! -e "$scratch/holes/speed_vs_error.csv" ] || { echo "FAIL: --rotating-holes 9 wrote a CSV"; fails=$((fails + 1)); }
if [ -n "$cuda" ]; then
  expect "pdsim-bench-cuda: --warmup '-5': give the untimed steps as a whole number >= 0" "$cuda" --warmup -5
  expect "pdsim-bench-cuda: --warmup '4k': give the untimed steps as a whole number >= 0" "$cuda" --warmup 4k
  expect "pdsim-bench-cuda: --batch '64': give SCENESxPARTICLES, e.g. 64x10000 (0x0: no batch)" "$cuda" --batch 64
  expect "pdsim-bench-cuda: --batch (in '64xk') 'k': give each batch scene's particles as a whole number >= 0" \
    "$cuda" --batch 64xk
  expect "pdsim-bench-cuda: --precision 'HALF': give FLOAT or DOUBLE" "$cuda" --precision HALF
  expect "pdsim-bench-cuda: --lanes (in '2,x') 'x': give threads per particle (0: the backend's choice) as a whole number >= 0" \
    "$cuda" --lanes 2,x
  expect "pdsim-bench-cuda: unknown flag --bogus" "$cuda" --bogus
else
  echo "pdsim-bench-cuda not built (no CUDA toolkit): its --warmup check is not run"
fi
exit $((fails > 0))
