#!/bin/bash
# Everything the GPU machine checks, in one call from the repo root:
#   bash tests/gpu/run_on_device.sh [OUT] [tests|bench|all]
# (PDSIM_PROFILE_SIZES="10000 1000000" adds the per-kernel split of bench/profile_cuda.sh;
#  PDSIM_LIGGGHTS_BUNDLE=FILE, an archive from bench/liggghts_bundle.sh carried along, adds
#  bench/run_cpu_vs_liggghts.sh on this host, for the CUDA / LIGGGHTS ratios)
# builds for sm_90, runs every test labelled gpu (the validation suite on CUDA, restart and
# determinism on CUDA, CPU-vs-CUDA parity) and the CUDA benchmarks, naming the card in OUT/.
# Without time for a build there: tests/gpu/carry_prebuilt.sh here, tests/gpu/run_prebuilt.sh there.
set -uo pipefail
out=${1:-${OUT:-/tmp/pdsim-gpu}}
what=${2:-all}
mkdir -p "$out"
[ -f .devdeps/unpack.sh ] && source .devdeps/unpack.sh
nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader | tee "$out/card.txt"
targets=$(cat tests/gpu/gpu_targets.txt)
cmake -S . -B build-gpu -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_ARCHITECTURES=90 > "$out/configure.log" 2>&1 \
  || { tail -30 "$out/configure.log"; exit 1; }
cmake --build build-gpu -j16 --target $targets > "$out/build.log" 2>&1 || { grep -E "error|Error" "$out/build.log" | head -40; exit 1; }
echo "build ok"
if [ "$what" != bench ]; then
  timeout ${PDSIM_GPU_TEST_BUDGET:-240} ctest --test-dir build-gpu -L gpu -j4 --output-on-failure \
    --timeout ${PDSIM_GPU_TEST_TIMEOUT:-300} > "$out/ctest-gpu.log" 2>&1
  tail -40 "$out/ctest-gpu.log"
  grep -h "double, 1000 steps\|float, " build-gpu/Testing/Temporary/LastTest*.log | head
fi
if [ "$what" != tests ]; then
  timeout ${PDSIM_GPU_BENCH_BUDGET:-180} build-gpu/bench/pdsim-bench-cuda ${PDSIM_BENCH_ARGS:-} 2>&1 \
    | tee "$out/bench-cuda.txt"
fi
if [ -n "${PDSIM_PROFILE_SIZES:-}" ]; then
  timeout ${PDSIM_PROFILE_BUDGET:-120} bash bench/profile_cuda.sh "$out/profile" $PDSIM_PROFILE_SIZES
fi
if [ -n "${PDSIM_LIGGGHTS_BUNDLE:-}" ]; then
  tar -xJf "$PDSIM_LIGGGHTS_BUNDLE" -C / --skip-old-files || { echo "liggghts bundle: could not unpack"; exit 1; }
  OMPI_MCA_plm_rsh_agent=cat timeout ${PDSIM_LIGGGHTS_BUDGET:-300} bash bench/run_cpu_vs_liggghts.sh \
    -n "${PDSIM_LIGGGHTS_SIZES:-1000 10000}" -r 1 -o "$out/liggghts" 2>&1 | tail -8
fi
