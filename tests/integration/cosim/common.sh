# Shared by the cosim test scripts: arguments, a fresh work dir, helpers. Sourced.
set -euo pipefail
PDSIM=$1 PDSIM_COUPLED=$2 COMPARE=$3 SRC=$4 WORK=$5
rm -rf "$WORK" && mkdir -p "$WORK"
SCENARIO=$SRC/scenarios/sdof-damper.pbtxt

fail() { echo "FAIL: $*"; exit 1; }

# wait_rows CSV N SECONDS: until CSV has N data rows (fails after SECONDS).
wait_rows() {
  local deadline=$((SECONDS + $3))
  while [ "$(($(wc -l < "$1" 2>/dev/null || echo 0) - 1))" -lt "$2" ]; do
    [ $SECONDS -lt $deadline ] || fail "$1 never reached $2 rows"
    sleep 0.1
  done
}

# external_instructions LOG: waits (30 s) for the line in which `pdsim run` says how to start an
# EXTERNAL particle solver and sets RUN_ID and SECRET from it.
external_instructions() {
  local line deadline=$((SECONDS + 30))
  local pattern='^waiting for an external service: start `pdsim-dem-serve --service dem-0 --run-id \([^ ]*\) --case 0 --secret-file \([^`]*\)`$'
  until line=$(grep "^waiting for an external service" "$1" 2>/dev/null) && [ -n "$line" ]; do
    [ $SECONDS -lt $deadline ] || { cat "$1"; fail "pdsim never said how to start the external service"; }
    sleep 0.1
  done
  echo "$line"
  RUN_ID=$(sed -n "s/$pattern/\1/p" <<< "$line")
  SECRET=$(sed -n "s/$pattern/\2/p" <<< "$line")
  [ -n "$RUN_ID" ] && [ -n "$SECRET" ] || fail "unexpected instructions: $line"
}

# child_pid LOG SERVICE: the pid `pdsim run` printed for SERVICE ("started dem-0 (pid 123)").
child_pid() {
  local deadline=$((SECONDS + 30))
  until grep -q "started $2 (pid" "$1" 2>/dev/null; do
    [ $SECONDS -lt $deadline ] || fail "$2 was never started"
    sleep 0.1
  done
  sed -n "s/^started $2 (pid \([0-9]*\)).*/\1/p" "$1"
}

# Timing under load (a shared 2-core CI machine): `t0=$(now)`, then `seconds_since $t0` prints
# the seconds since, to 0.01 s, and `at_most S LIMIT` is true when S <= LIMIT. Bash's SECONDS
# counts whole seconds, too coarse for the limits of a few seconds these checks use.
now() { echo "${EPOCHREALTIME/,/.}"; }
seconds_since() { awk -v t0="$1" -v t1="${EPOCHREALTIME/,/.}" 'BEGIN { printf "%.2f", t1 - t0 }'; }
at_most() { awk -v s="$1" -v limit="$2" 'BEGIN { exit !(s <= limit) }'; }

# friction_study FILE WINDOWS: the shipped sdof damper cut to 30 grains, WINDOWS windows, no
# time series, and a study of four friction values (four cases).
friction_study() {
  sed -e "s/^control {.*}/control { periods_per_window: 1 windows: $2 study { parameter: FRICTION values: [0.1, 0.2, 0.3, 0.4] } }/" \
      -e 's/count: 150/count: 30/' -e 's/time_series: true/time_series: false/' "$SCENARIO" > "$1"
  grep -q "values: \[0.1, 0.2, 0.3, 0.4\]" "$1" || fail "the test scenario was not made"
}

# refused NAME EXPECTED ARGS...: ARGS exits 2, its message has EXPECTED, and it started nothing.
refused() {
  local name=$1 expected=$2; shift 2
  local rc=0
  "$@" > "$WORK/$name.log" 2>&1 || rc=$?
  cat "$WORK/$name.log"
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2"
  grep -qF -- "$expected" "$WORK/$name.log" || fail "$name: the message lacks: $expected"
  ! grep -q "started" "$WORK/$name.log" || fail "$name: a service was started"
}
