# Shared by the MBDyn integration tests: arguments, MBDyn or a skip, a fresh work dir. Sourced.
set -euo pipefail
PDSIM=$1 SRC=$2 WORK=$3
MBDYN_BIN=${MBDYN:-$(command -v mbdyn || true)}
if [ -z "$MBDYN_BIN" ] || [ ! -x "$MBDYN_BIN" ]; then
  echo "SKIP: MBDyn not found (no \`mbdyn\` on PATH and MBDYN unset); install it from its sources (docs/mbdyn.md)"
  exit 77
fi
export MBDYN=$MBDYN_BIN
rm -rf "$WORK" && mkdir -p "$WORK"
# A short, unique socket path (unix paths are limited to 107 characters).
SOCK=/tmp/pdsim-mbdyn-test-$$.sock
trap 'rm -f "$SOCK"' EXIT

fail() { echo "FAIL: $*"; exit 1; }

# mbdyn_copy MBD_IN MBD_OUT: the input with this test's socket path.
mbdyn_copy() { sed "s|path, \"[^\"]*\"|path, \"$SOCK\"|" "$1" > "$2"; }

# scenario_copy PBTXT_IN PBTXT_OUT MBD: the scenario on that input, MBDyn's files in WORK.
scenario_copy() {
  sed -e "s|input_file: \"[^\"]*\"|input_file: \"$3\" output_prefix: \"$WORK/mbdyn-$(basename "$2" .pbtxt)/mbdyn\"|" "$1" > "$2"
}

# no_mbdyn_left MBD: fails if an MBDyn on that input still runs.
no_mbdyn_left() {
  sleep 0.5
  ! pgrep -f -- "-f $1" > /dev/null || fail "an MBDyn on $1 is still running"
}
