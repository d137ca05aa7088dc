#!/usr/bin/env bash
# Packs pdsim-bench-cuda binaries for the GPU machine, built here (nvcc, no card needed), so that
# its device time goes to timing and a baseline meets the same card in the same call:
#   bench/carry_bench.sh DIR NAME BUILD    the bench of BUILD, a build folder configured with
#                                          -DCMAKE_CUDA_ARCHITECTURES=90 (built first)
#   bench/carry_bench.sh DIR NAME REV      the bench of commit REV (a baseline), built in a git
#                                          worktree outside the repo (about 8 minutes on 2 cores)
# DIR/NAME.xz is the stripped binary (about 4 MB); carry DIR (inside the repo, ignored) and run
# them there with bench/run_carried_bench.sh. For one kernel file edited: bench/cuda_variant.sh.
set -euo pipefail
usage="usage: carry_bench.sh DIR NAME BUILD|REV"
dir=${1:?$usage}; name=${2:?$usage}; from=${3:?$usage}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ -d "$from" ]; then
  build=$(realpath "$from")
else
  rev=$(git -C "$root" rev-parse --verify --quiet "$from^{commit}") \
    || { echo "carry_bench: '$from' is neither a build folder nor a commit of $root" >&2; exit 2; }
  tree=${PDSIM_BENCH_TREES:-/tmp/pdsim-bench-trees}/${rev:0:12}
  [ -d "$tree" ] || git -C "$root" worktree add --detach -q "$tree" "$rev"
  build=$tree/build
  [ -f "$build/CMakeCache.txt" ] || cmake -S "$tree" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CUDA_ARCHITECTURES=90 > /dev/null
fi
grep -Eq '^CMAKE_CUDA_ARCHITECTURES:[A-Z]+=90$' "$build/CMakeCache.txt" 2>/dev/null \
  || { echo "carry_bench: $build is not configured with -DCMAKE_CUDA_ARCHITECTURES=90" >&2; exit 2; }
cmake --build "$build" -j "$(nproc)" --target pdsim-bench-cuda > /dev/null
mkdir -p "$dir"
strip -o "$dir/$name" "$build/bench/pdsim-bench-cuda"
xz -T0 -3 -f "$dir/$name"
echo "carry_bench: $dir/$name.xz ($(du -h "$dir/$name.xz" | cut -f1)) from $from"
