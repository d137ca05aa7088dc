#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (as root) and for every later run:
#   bash deploy/setup.sh run [SCENARIO] [OUT] [FLAGS...] install what is missing, build what a run
#                                             needs (Release; the CUDA backend where a card is, or
#                                             PDSIM_CUDA=ON), run a scenario (FLAGS to pdsim /
#                                             pdsim-dem, e.g. --force)
#   bash deploy/setup.sh test [--sanitize]   install what is missing, build everything (the CUDA
#                                             backend wherever nvcc is), run the test suite
# Both are idempotent: installed packages and an up-to-date build are not redone.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PDSIM_BUILD_DIR:-$root/build}

packages=(cmake ninja-build g++ pkg-config protobuf-compiler libprotobuf-dev libeigen3-dev
          libspdlog-dev libgtest-dev googletest cyclonedds-dev cyclonedds-tools libssl-dev liggghts
          gnuplot-nox python3 openssl iproute2 dpkg-dev file)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  echo "setup: installing ${missing[*]}"
  [ "$(id -u)" = 0 ] || { echo "setup: run as root to install packages (or install: ${missing[*]})" >&2; exit 1; }
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

# The CUDA backend of a `run`: where a card answers (nvidia-smi -L), or asked with PDSIM_CUDA=ON;
# elsewhere its kernels would cost most of a fresh machine's build and never run. `test`
# compiles it wherever nvcc is (so CI catches a CUDA compile error).
run_cuda() {
  case "${PDSIM_CUDA:-auto}" in
    ON|on|1) echo ON ;;
    OFF|off|0) echo OFF ;;
    *) if command -v nvidia-smi >/dev/null && nvidia-smi -L >/dev/null 2>&1; then echo ON; else echo OFF; fi ;;
  esac
}

configure_and_build() {  # $1 build dir, $2 PDSIM_CUDA (ON|OFF), $3 targets ("" = all), rest: cmake arguments
  local dir=$1 cuda=$2 targets=$3; shift 3
  if [ ! -f "$dir/build.ninja" ]; then
    cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPDSIM_CUDA="$cuda" "$@"
  elif [ "$cuda" = ON ] && grep -q '^PDSIM_CUDA:BOOL=OFF$' "$dir/CMakeCache.txt"; then
    cmake -S "$root" -B "$dir" -DPDSIM_CUDA=ON  # a build a `run` made without the CUDA backend
  fi
  # shellcheck disable=SC2086  # targets: a list of names
  cmake --build "$dir" -j "$(nproc)" ${targets:+--target $targets}
}

cmd=${1:-}
shift || true
case "$cmd" in
  run)
    install_missing
    # Only what a run needs: the orchestrator, its two services and the standalone runner.
    configure_and_build "$build" "$(run_cuda)" "pdsim pdsim-dem-serve pdsim-adapter pdsim-dem"
    scenario=${1:-$root/scenarios/saeki-horizontal-short.pbtxt}
    out=${2:-$root/runs/$(basename "$scenario" .pbtxt)}
    flags=("${@:3}")  # e.g. --force: replace the results of an earlier run in OUT
    # A co-simulation scenario (structure + coupling) runs over DDS; a bare scene standalone.
    if grep -qE '^[[:space:]]*(structure|coupling)[[:space:]]*[{:]' "$scenario"; then
      "$build/bin/pdsim" run "$scenario" --out "$out" "${flags[@]}"
      echo "setup: results in $out (summary.json, windows.csv, report.md and its plots; cases/NNN per case)"
    else
      "$build/services/dem/pdsim-dem" run "$scenario" --out "$out" "${flags[@]}"
      echo "setup: results in $out (summary.json, wrench.csv, energy.csv, particles.csv, vtk/)"
    fi
    ;;
  test)
    install_missing
    if [ "${1:-}" = "--sanitize" ]; then
      # ASan + UBSan build of everything; the unit and validation tests run under it (not the
      # LIGGGHTS peer run, which would take ten minutes sanitized and adds no new code paths).
      configure_and_build "$root/build-asan" ON "" -DPDSIM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
      cd "$root/build-asan" && ctest --output-on-failure -j "$(nproc)" -L 'unit|validation' -E LiggghtsPeer
    else
      configure_and_build "$build" ON ""
      cd "$build" && ctest --output-on-failure -j "$(nproc)" --timeout 600
    fi
    ;;
  *)
    echo "usage: bash deploy/setup.sh run [SCENE.pbtxt] [OUT_DIR] [--force] | test [--sanitize]" >&2
    exit 2
    ;;
esac
