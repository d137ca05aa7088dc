# pdsim validate: the plan of a valid scenario or scene, exit 0, nothing started or written; a
# bad scenario, file or flag, exit 2 with the field, the value and the fix.
source "$(dirname "$0")/common.sh"
cd "$WORK"
expect() {  # expect RC PATTERN... : the last run's exit code and every pattern in its output
  local rc=$1; shift
  [ "$got" -eq "$rc" ] || { cat out.txt; fail "exit $got, expected $rc"; }
  for p in "$@"; do grep -q -- "$p" out.txt || { cat out.txt; fail "\`$p\` missing"; }; done
}
validate() { got=0; "$PDSIM" validate "$@" > out.txt 2>&1 || got=$?; }

validate "$SCENARIO" --backend cpu
expect 0 "a valid scenario (pdsim run); 1 case(s)" "case 0: 150 particles; DEM step" \
  "DEM steps an exchange (automatic" "exchanges a window of" "10 window(s)" \
  "particle solver on cpu: .* a step (200 steps timed here)"
! grep -q "started" out.txt || fail "a service was started"
[ "$(ls)" = out.txt ] || fail "validate wrote $(ls)"

validate "$SRC/scenarios/hertz-steel-bead.pbtxt" --backend cpu
expect 0 "a valid scene (pdsim-dem run); 1 particles; step" "steps for 3.2e-05 s"

sed 's/mass: 2$/mass: -2/' "$SCENARIO" > bad.pbtxt
validate bad.pbtxt
expect 2 "field \`structure.sdof.mass\` = -2" "e.g. mass: 2"
validate missing.pbtxt
expect 2 "cannot read scenario file \`missing.pbtxt\`" "check the path"
validate "$SCENARIO" --backend gpu
expect 2 "\-\-backend gpu: unknown backend; use auto, cpu or cuda"
validate
expect 2 "validate needs a scenario or scene file"
echo PASS
