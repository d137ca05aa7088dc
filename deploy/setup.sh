#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (as root) and for every later run:
#   bash deploy/setup.sh run [SCENARIO] [OUT] [FLAGS...] install what is missing, build (Release),
#                                             run a scenario (FLAGS to pdsim / pdsim-dem, e.g. --force)
#   bash deploy/setup.sh test [--sanitize]   install what is missing, build, run the test suite
# Both are idempotent: installed packages and an up-to-date build are not redone.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${PDSIM_BUILD_DIR:-$root/build}

packages=(cmake ninja-build g++ pkg-config protobuf-compiler libprotobuf-dev libeigen3-dev
          libspdlog-dev libgtest-dev googletest cyclonedds-dev cyclonedds-tools libssl-dev liggghts
          gnuplot-nox python3)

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

configure_and_build() {  # $1 build dir, rest: extra cmake arguments
  local dir=$1; shift
  if [ ! -f "$dir/build.ninja" ]; then
    cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
  fi
  cmake --build "$dir" -j "$(nproc)"
}

cmd=${1:-}
shift || true
case "$cmd" in
  run)
    install_missing
    configure_and_build "$build"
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
      configure_and_build "$root/build-asan" -DPDSIM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
      cd "$root/build-asan" && ctest --output-on-failure -j "$(nproc)" -L 'unit|validation' -E LiggghtsPeer
    else
      configure_and_build "$build"
      cd "$build" && ctest --output-on-failure -j "$(nproc)" --timeout 600
    fi
    ;;
  *)
    echo "usage: bash deploy/setup.sh run [SCENE.pbtxt] [OUT_DIR] [--force] | test [--sanitize]" >&2
    exit 2
    ;;
esac
