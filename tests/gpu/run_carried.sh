#!/usr/bin/env bash
# One device call for what carry_prebuilt.sh and bench/carry_bench.sh packed, from the repo root:
#   bash tests/gpu/run_carried.sh OUT [DEADLINE_S]
# carrying .devdeps, .devpre, .devbench and nothing else. First the benches, alone on the card
# (BENCH_SPECS, default "base new": bench/run_carried_bench.sh specs; empty skips them), then the
# gpu suite once per SUITE_VARIANTS entry at the same time (default: one run as built; e.g.
# "PDSIM_CUDA_DRIFT_IN_FORCES=0 PDSIM_CUDA_DRIFT_IN_FORCES=1"), JOBS (10) tests at a time in
# all, each within TEST_TIMEOUT (250) s, all done by DEADLINE_S (540) s from the start, so that
# what ran comes back under OUT before the call's limit. SUITE_FIRST=1 runs the suite first,
# leaving BENCH_RESERVE (120) s for the benches after it, for a call that must validate a change
# before it times it; FIRST (run_prebuilt.sh) picks the tests to start first. Prints the card,
# every bench line, each suite's counts and failures with their log tails.
set -uo pipefail
out=${1:?usage: run_carried.sh OUT [DEADLINE_S]}
deadline=${2:-540}
t0=$(date +%s)
mkdir -p "$out"
[ -f .devdeps/unpack.sh ] && source .devdeps/unpack.sh > /dev/null 2>&1
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/card.txt"
run_benches() {
  local specs=${BENCH_SPECS-base new}
  [ -n "$specs" ] || return 0
  mkdir -p /tmp/pdsim-beds
  # shellcheck disable=SC2086  # one word per spec
  PDSIM_BENCH_BED_DIR=/tmp/pdsim-beds bash bench/run_carried_bench.sh .devbench $specs 2>&1 | tee "$out/bench.txt"
}
run_suites() {  # within $1 s
  local variants=${SUITE_VARIANTS:--} left=$1 k=0 v vars done_count
  local -a list
  read -r -a list <<< "$variants"
  local jobs=$(( ${JOBS:-10} / ${#list[@]} )); [ "$jobs" -ge 1 ] || jobs=1
  local serial=1
  [ "${#list[@]}" -gt 1 ] && serial=0  # a test that fills the card must not share it
  echo "### gpu suite: ${#list[@]} run(s) at once, $jobs at a time each, $left s; tests that run alone: $([ $serial = 1 ] && echo after the others || echo skipped)"
  for v in "${list[@]}"; do
    vars=; [ "$v" = - ] || vars=$v
    ( env $vars JOBS=$jobs SERIAL=$serial TEST_TIMEOUT=${TEST_TIMEOUT:-250} timeout "$left" \
        bash tests/gpu/run_prebuilt.sh .devpre "$out/suite$k" > "$out/suite$k.txt" 2>&1 ) &
    k=$((k + 1))
  done
  wait
  k=0
  for v in "${list[@]}"; do
    echo "### suite $k (${v/#-/as built})"
    cat "$out/suite$k.txt"
    done_count=$(wc -l < "$out/suite$k/results.txt" 2>/dev/null || echo 0)
    echo "$done_count of $(cat .devpre/tests.tsv .devpre/serial.tsv 2>/dev/null | wc -l) tests finished"
    rm -rf "$out/suite$k/logs"  # the failures' tails are printed above; a call returns few files
    k=$((k + 1))
  done
}
elapsed() { echo $(( $(date +%s) - t0 )); }
if [ "${SUITE_FIRST:-0}" = 1 ]; then
  run_suites $(( deadline - ${BENCH_RESERVE:-120} - $(elapsed) ))
  run_benches
else
  run_benches
  run_suites $(( deadline - $(elapsed) ))
fi
echo "total $(( $(date +%s) - t0 )) s"
