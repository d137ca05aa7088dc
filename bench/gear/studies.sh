#!/usr/bin/env bash
# The gear pair's parameter studies (docs/gear.md, Studies): scenarios/gear-pair-damper.pbtxt as
# shipped (operating speed, 250-4000 rpm) and with its study replaced by particle radius,
# friction, restitution or fill fraction at 1000 rpm, each run by `pdsim run` (concurrent cases,
# the cases without particles included) into OUT/STUDY, with its report.md and plots. Prints
# each study's plots/gear_reduction.dat (study value, reductions of DTE, mesh force, alpha_1,
# alpha_2 in %, and Omega^2 R / a_vib at the pinion's holes) and writes them to OUT/studies.md
# with the machine, date and commit.
#
#   bench/gear/studies.sh [--build DIR] [--out DIR] [--backend cpu|cuda] [--only "speed friction"]
#                         [--batch N]
#
# --batch N: N cases share one particle solver process, their scenes advanced together where
# they share the time step and exchange interval (pdsim run --batch; on CUDA one launch).
#
# Studies: speed radius friction restitution fill (default: these five, 28 cases in all), and
# highspeed (4000, 8000 and 16000 rpm, 6 cases).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="$root/build" out=gear-studies backend=cpu only="speed radius friction restitution fill" batch=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --backend) backend="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --batch) batch="$2"; shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) echo "studies.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
pdsim="$build/bin/pdsim"
[ -x "$pdsim" ] || { echo "studies.sh: $pdsim is missing; build pdsim first" >&2; exit 2; }
# Each study's line in control, replacing the shipped speed study.
study_line() {
  case "$1" in
    speed) echo "study { parameter: OPERATING_SPEED values: [250, 500, 1000, 2000, 4000] }" ;;
    radius) echo "study { parameter: PARTICLE_RADIUS values: [0.001, 0.00125, 0.0015, 0.002] }" ;;
    friction) echo "study { parameter: FRICTION values: [0.05, 0.1, 0.3, 0.6] }" ;;
    restitution) echo "study { parameter: RESTITUTION values: [0.3, 0.6, 0.9] }" ;;
    fill) echo "study { parameter: FILL_FRACTION values: [0.5, 0.7, 0.9] }" ;;
    # Past the shipped range, where Omega^2 R reaches 10^4 g: the grains then hit the walls at
    # up to 40 m/s, which the particle step must resolve (characteristic_speed 40).
    highspeed) echo "study { parameter: OPERATING_SPEED values: [4000, 8000, 16000] }" ;;
    *) echo "studies.sh: unknown study \`$1\`; give speed, radius, friction, restitution, fill or highspeed" >&2; exit 2 ;;
  esac
}
for s in $only; do study_line "$s" > /dev/null; done
mkdir -p "$out"
out="$(cd "$out" && pwd)"
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  echo "host: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "backend: $backend, batch: $batch"
} | tee "$out/studies.md"
for s in $only; do
  run="$out/$s"
  rm -rf "$run"; mkdir -p "$run"
  speed_fix=""
  [ "$s" = highspeed ] && speed_fix="s/characteristic_speed: 10 }/characteristic_speed: 40 }/"
  sed -e "s/^  study { parameter: OPERATING_SPEED.*/  $(study_line "$s")/" -e "$speed_fix" \
    "$root/scenarios/gear-pair-damper.pbtxt" > "$out/$s.pbtxt"
  grep -q "$(study_line "$s" | cut -d' ' -f4)" "$out/$s.pbtxt" ||
    { echo "studies.sh: could not set the $s study in $out/$s.pbtxt" >&2; exit 1; }
  echo "study $s ..."
  start=$(date +%s)
  "$pdsim" run "$out/$s.pbtxt" --backend "$backend" --batch "$batch" --out "$run" > "$out/$s.log" 2>&1 ||
    { echo "studies.sh: the $s study failed; see $out/$s.log" >&2; exit 1; }
  { echo; echo "## $s ($(( $(date +%s) - start )) s wall)"; echo '```'
    cat "$run/plots/gear_reduction.dat"; echo '```'; } | tee -a "$out/studies.md"
done
