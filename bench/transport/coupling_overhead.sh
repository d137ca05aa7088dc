#!/usr/bin/env bash
# The share of wall time spent in coupling: sdof-damper at n DEM steps per exchange, run as
# three DDS processes (`pdsim run`) and in one process (`pdsim-coupled`, no DDS) on the same
# scenario copy, hence the same exchanges. overhead = (t_dds - t_inproc) / t_dds, from the
# median wall time of REPEATS runs each (process start to exit: includes DDS start-up and
# discovery, which the in-process run does not have).
#   bench/transport/coupling_overhead.sh BUILD_DIR [N ...]   (default N: 1 10 21 100)
# BUILD_DIR: a Release build tree with pdsim, pdsim-dem-serve, pdsim-adapter (bin/) and
# pdsim-coupled (services/coupling/) built.
#   REPEATS=3 by default; WORK=/tmp/pdsim-coupling-overhead by default.
# Not a test: the numbers depend on the machine and its load (the script prints both).
set -euo pipefail
BUILD=${1:?usage: coupling_overhead.sh BUILD_DIR [N ...]}
PDSIM=$BUILD/bin/pdsim COUPLED=$BUILD/services/coupling/pdsim-coupled
[ -x "$PDSIM" ] && [ -x "$COUPLED" ] || { echo "need $PDSIM and $COUPLED" >&2; exit 2; }
shift
NS=${*:-1 10 21 100}
REPEATS=${REPEATS:-3}
SRC=$(cd "$(dirname "$0")/../.." && pwd)
WORK=${WORK:-/tmp/pdsim-coupling-overhead}
rm -rf "$WORK" && mkdir -p "$WORK"

# wall CMD...: seconds the command took (fails the script if the command fails).
wall() {
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > "$WORK/last.log" 2>&1 || { cat "$WORK/last.log"; echo "FAILED: $*" >&2; exit 1; }
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%5s %10s %10s %10s %9s  %s\n" n exchanges t_inproc_s t_dds_s overhead "(median of $REPEATS)"
for n in $NS; do
  scenario=$WORK/sdof-damper-n$n.pbtxt
  sed "s/^coupling { scheme: SERIAL }/coupling { scheme: SERIAL dem_steps_per_exchange: $n }/" \
    "$SRC/scenarios/sdof-damper.pbtxt" > "$scenario"
  grep -q "dem_steps_per_exchange: $n" "$scenario" || { echo "could not set n in $scenario" >&2; exit 1; }
  inproc=() dds=()
  for r in $(seq "$REPEATS"); do
    # Alternate the two so that a load change hits both alike.
    inproc+=("$(wall "$COUPLED" "$scenario" --out "$WORK/inproc-$n-$r")")
    dds+=("$(wall "$PDSIM" run "$scenario" --out "$WORK/dds-$n-$r")")
  done
  exchanges=$(python3 -c "import json; print(json.load(open('$WORK/dds-$n-1/summary.json'))['exchanges'])")
  ti=$(printf "%s\n" "${inproc[@]}" | median)
  td=$(printf "%s\n" "${dds[@]}" | median)
  printf "%5s %10s %10.3f %10.3f %8.1f%%  inproc [%s] dds [%s]\n" "$n" "$exchanges" "$ti" "$td" \
    "$(echo "100 * ($td - $ti) / $td" | bc -l)" "${inproc[*]}" "${dds[*]}"
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
