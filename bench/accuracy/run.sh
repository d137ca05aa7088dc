#!/usr/bin/env bash
# Speed against error: runs pdsim-speed-vs-error (built beforehand, e.g.
#   cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release && ninja -C build pdsim-speed-vs-error)
# and turns its CSV into OUT/speed_vs_error.png (gnuplot: wall time against the worst relative
# error, log-log, one series per family; Hertz impact, PMB cylinder and spinning disk panels)
# and OUT/speed_vs_error.md (the tables).
#   bench/accuracy/run.sh [--backend auto|cpu|cuda] [OUT]      (OUT default: speed-vs-error)
# Environment: PDSIM_BUILD (build directory, default build/), PDSIM_ACCURACY_ARGS (more flags
# for the program, after --case all, so they may narrow it: e.g. "--case rotating", or
# "--case pmb --pmb-models HERTZ-MINDLIN --pmb-reference 128").
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
backend=cpu
out=speed-vs-error
while [ $# -gt 0 ]; do
  case "$1" in
    --backend) backend="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) out="$1"; shift ;;
  esac
done
build="${PDSIM_BUILD:-$root/build}"
prog="$build/bench/accuracy/pdsim-speed-vs-error"
[ -x "$prog" ] || { echo "run.sh: $prog not found; build the target pdsim-speed-vs-error first" >&2; exit 2; }
mkdir -p "$out"
start=$(date +%s)
# shellcheck disable=SC2086  # PDSIM_ACCURACY_ARGS is a list of flags
"$prog" --backend "$backend" --case all --out "$out" ${PDSIM_ACCURACY_ARGS:-} 2>&1 | tee "$out/log.txt"
echo "sweep: $(( $(date +%s) - start )) s" | tee -a "$out/log.txt"
"$here/plot.sh" "$out"
"$here/table.sh" "$out" > "$out/speed_vs_error.md"
echo "wrote $out/speed_vs_error.csv, reference.csv, speed_vs_error.png, speed_vs_error.md"
