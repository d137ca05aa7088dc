#!/usr/bin/env bash
# Run the LIGGGHTS side of the PMB-cylinder peer test and print its time-averaged dissipated power.
#
#   run_liggghts.sh [-o WORKDIR] [make_input.py options ...]
#
# The regime (scene, contact law, drive, dt, windows) is make_input.py's defaults; any option
# given here overrides it (e.g. --seed 2). Writes WORKDIR/{in.cylinder,particles.data,setup.json,
# pin.dat,emech.dat,log.liggghts,result.json} and prints one line per averaging window, then
#   P_DISS_W=<mean over the windows>   P_DISS_SPREAD=<max |window - mean| / mean>
# LIGGGHTS: $LIGGGHTS, else `liggghts` on PATH (Debian package liggghts 3.8.0). Exit status 2 if
# LIGGGHTS is missing (the test can then be skipped), 1 on any other failure.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work=""
if [[ "${1:-}" == "-o" ]]; then
  work="$2"
  shift 2
fi
if [[ -z "$work" ]]; then
  work="$(mktemp -d "${TMPDIR:-/tmp}/pmb-cylinder-liggghts.XXXXXX")"
fi
exe="${LIGGGHTS:-liggghts}"
if ! command -v "$exe" >/dev/null 2>&1; then
  echo "run_liggghts.sh: LIGGGHTS executable '$exe' not found" >&2
  exit 2
fi

mkdir -p "$work"
python3 "$here/make_input.py" --out "$work" "$@" > /dev/null
start=$(date +%s.%N)
if ! (cd "$work" && "$exe" -in in.cylinder -log log.liggghts -screen none -nocite); then
  echo "run_liggghts.sh: LIGGGHTS failed, see $work/log.liggghts" >&2
  tail -n 20 "$work/log.liggghts" >&2 || true
  exit 1
fi
end=$(date +%s.%N)
python3 "$here/analyze.py" "$work" > "$work/result.json"
python3 - "$work/result.json" "$start" "$end" <<'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
for i, w in enumerate(r["windows"]):
    print(f"window {i}: t = {w['t_start']:.3f} .. {w['t_end']:.3f} s after the shaking starts: "
          f"P_diss = {w['p_diss']:.6g} W  (mean input power {w['p_in']:.6g} W)")
print(f"LIGGGHTS wall time {float(sys.argv[3]) - float(sys.argv[2]):.1f} s; run directory "
      f"{r['run']}")
print(f"P_DISS_W={r['mean_p_diss']:.6g}   P_DISS_SPREAD={r['max_rel_dev']:.4f}")
EOF
