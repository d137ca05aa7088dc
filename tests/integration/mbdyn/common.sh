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

# run_mbdyn_pair DIR NAME: DIR/NAME.mbd and DIR/NAME.pbtxt with this test's socket, run into
# WORK/run (MBDyn's files in WORK/mbdyn-NAME/); fails if the run fails or leaves an MBDyn.
run_mbdyn_pair() {
  mbdyn_copy "$1/$2.mbd" "$WORK/$2.mbd"
  scenario_copy "$1/$2.pbtxt" "$WORK/$2.pbtxt" "$WORK/$2.mbd"
  "$PDSIM" run "$WORK/$2.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 || { cat "$WORK/run.log"; fail "the $2 run failed"; }
  no_mbdyn_left "$WORK/$2.mbd"
}
