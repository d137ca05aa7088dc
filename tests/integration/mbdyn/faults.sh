# What goes wrong with MBDyn, and what the user reads: each case exits non-zero with a message
# that names what to fix (and the MBDyn log when MBDyn ran), and leaves no MBDyn running.
source "$(dirname "$0")/common.sh"
BASE=$SRC/scenarios/mbdyn/sdof-damper.pbtxt

# run_case NAME EXPECTED_RC PATTERN...: runs $WORK/NAME.pbtxt, checks the exit code and that
# the output matches every PATTERN (grep -E).
run_case() {
  local name=$1 want=$2; shift 2
  local rc=0
  timeout 120 "$PDSIM" run "$WORK/$name.pbtxt" --out "$WORK/run-$name" > "$WORK/$name.log" 2>&1 || rc=$?
  echo "--- $name: exit $rc"; grep -E 'mbdyn|MBDyn|failed|error' "$WORK/$name.log" | head -5 || true
  [ "$rc" -eq "$want" ] || { cat "$WORK/$name.log"; fail "$name: exit $rc, expected $want"; }
  for p in "$@"; do grep -qE -- "$p" "$WORK/$name.log" || { cat "$WORK/$name.log"; fail "$name: no \`$p\` in the output"; }; done
  no_mbdyn_left "$WORK/$name.mbd"
}

# 1. A bad MBDyn input (an unknown element): MBDyn exits with an error; the log is named.
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/bad-input.mbd"
sed -i 's|  body: 1, 1, M,|  bogus element: 1;\n  body: 1, 1, M,|' "$WORK/bad-input.mbd"
scenario_copy "$BASE" "$WORK/bad-input.pbtxt" "$WORK/bad-input.mbd"
run_case bad-input 1 "MBDyn \(.*\) exited with status" "mbdyn-bad-input/mbdyn.log"

# 2. Node-count mismatch found at negotiation (the count is a variable the scanner cannot read).
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/node-count.mbd"
sed -i -e 's|^begin: data;|set: const integer NN = 1;\nbegin: data;|' -e 's|^    1,$|    NN,|' "$WORK/node-count.mbd"
sed -e "s|excitation { node: 1|excitation { node: 0|" "$BASE" > "$WORK/node-count.tmp"
scenario_copy "$WORK/node-count.tmp" "$WORK/node-count.pbtxt" "$WORK/node-count.mbd"
run_case node-count 1 "refused the negotiation \(2 nodes" "mbdyn-node-count/mbdyn.log"

# 3. MBDyn ends before pdsim does (its final time is reached).
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/final-time.mbd"
sed -i 's|final time: forever;|final time: 0.01;|' "$WORK/final-time.mbd"
scenario_copy "$BASE" "$WORK/final-time.pbtxt" "$WORK/final-time.mbd"
run_case final-time 1 "MBDyn ended its simulation" "final time"

# 4. The time step disagrees with the input's: refused before anything starts, naming both.
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/time-step.mbd"
sed -i 's|set: const real DT = 5e-5;|set: const real DT = 1e-4;|' "$WORK/time-step.mbd"
scenario_copy "$BASE" "$WORK/time-step.pbtxt" "$WORK/time-step.mbd"
run_case time-step 2 "structure.mbdyn.time_step" "time step: 0.0001" "time-step.mbd"
! grep -q "started" "$WORK/time-step.log" || fail "time-step: a service was started"

# 5. TIGHT whose iterates cannot settle in one particle run per step: the limit is named.
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/tight-limit.mbd"
sed -i 's|coupling, loose,|coupling, tight,|' "$WORK/tight-limit.mbd"
sed -e 's|coupling: LOOSE|coupling: TIGHT tight_max_iterations: 1|' "$BASE" > "$WORK/tight-limit.tmp"
scenario_copy "$WORK/tight-limit.tmp" "$WORK/tight-limit.pbtxt" "$WORK/tight-limit.mbd"
run_case tight-limit 1 "did not settle within structure.mbdyn.tight_max_iterations = 1" "tight_tolerance"

# 6. TIGHT with the PARALLEL scheme, and several cases at once: refused before anything starts.
sed -e 's|coupling { scheme: SERIAL|coupling { scheme: PARALLEL|' "$WORK/tight-limit.tmp" > "$WORK/tight-parallel.tmp"
scenario_copy "$WORK/tight-parallel.tmp" "$WORK/tight-parallel.pbtxt" "$WORK/tight-limit.mbd"
cp "$WORK/tight-limit.mbd" "$WORK/tight-parallel.mbd"
run_case tight-parallel 2 "coupling.scheme. = PARALLEL.*write scheme: SERIAL"
sed -e 's|^control { periods_per_window: 1 }|control { periods_per_window: 1 amplitude_control { level { values: [0.5, 1] } } }|' "$BASE" > "$WORK/cases.tmp"
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/cases.mbd"
scenario_copy "$WORK/cases.tmp" "$WORK/cases.pbtxt" "$WORK/cases.mbd"
run_case cases 2 "control.concurrent_cases. = 0.*write concurrent_cases: 1"

# 7. A socket left by an earlier run: removed with a warning, and the run goes on.
if command -v python3 > /dev/null; then
  python3 -c "import socket,sys; s=socket.socket(socket.AF_UNIX); s.bind(sys.argv[1])" "$SOCK"
  [ -S "$SOCK" ] || fail "could not leave a socket behind"
  mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/leftover.mbd"
  sed -e 's|control { periods_per_window: 1 }|control { periods_per_window: 1 windows: 1 }|' "$BASE" > "$WORK/leftover.tmp"
  scenario_copy "$WORK/leftover.tmp" "$WORK/leftover.pbtxt" "$WORK/leftover.mbd"
  run_case leftover 0 "removing the socket .* left by an earlier run"
else
  echo "--- leftover: skipped (no python3 to leave a socket behind)"
fi
echo PASS
