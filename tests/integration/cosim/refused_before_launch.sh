# What a service would refuse at start-up is refused by `pdsim run` before it launches anything:
# exit 2, the message naming the field (or what is missing) and the fix, no service started, no
# results directory. Then the command line's own refusals: `--out ""` and a directory given as
# the scenario.
source "$(dirname "$0")/common.sh"

# refused NAME SCENARIO PATTERN [ENV...]: pdsim run exits 2 with PATTERN and starts nothing.
refused() {
  local name=$1 scenario=$2 pattern=$3; shift 3
  local rc=0
  env "$@" "$PDSIM" run "$scenario" --out "$WORK/$name" > "$WORK/$name.log" 2>&1 || rc=$?
  [ $rc -eq 2 ] || { cat "$WORK/$name.log"; fail "$name: exit $rc, expected 2"; }
  grep -qF -- "$pattern" "$WORK/$name.log" || { cat "$WORK/$name.log"; fail "$name: no \`$pattern\`"; }
  ! grep -q "started" "$WORK/$name.log" || fail "$name: a service was started"
  [ ! -e "$WORK/$name" ] || fail "$name: the results directory was created"
  echo "$name: refused: $(head -1 "$WORK/$name.log")"
}

# The steps-per-contact guard (the particle solver's set-up; it exited 1 from dem-0).
sed 's/fraction_of_contact: 0.03125/fraction_of_contact: 0.5/' "$SCENARIO" > "$WORK/unsafe.pbtxt"
refused unsafe "$WORK/unsafe.pbtxt" \
  "field \`scene.time_step\`: dt = 3.25605e-05 s gives only 2.27 steps per contact"

# An axis whose length overflows (normalised to 0 inside the services).
sed 's/axis { z: 1 } radius: 0.01/axis { z: -1e308 } radius: 0.01/' "$SCENARIO" > "$WORK/axis.pbtxt"
refused axis "$WORK/axis.pbtxt" \
  "field \`scene.body[0].cavity[0].cylinder.axis\` = { x: 0 y: 0 z: -1e308 }: cylinder.axis must have a length in [1e-6, 1e6] (it has 1e308)"

# One case of several fails its set-up: with a fixed step, the study's smaller grains get too
# few steps per contact. The case is named.
sed -e 's/control { periods_per_window: 1 }/control { periods_per_window: 1 study { parameter: PARTICLE_RADIUS values: [0.0015, 0.0002] } }/' \
    -e 's/time_step { fraction_of_contact: 0.03125 }/time_step { absolute: 2.3e-6 }/' "$SCENARIO" > "$WORK/study.pbtxt"
refused study "$WORK/study.pbtxt" "study.pbtxt (case 1): field \`scene.time_step\`: dt = 2.3e-06 s gives only"

# MBDyn missing: the adapter found out when it started MBDyn, after the particles had settled.
if [ -z "$(PATH=/usr/bin:/bin command -v mbdyn)" ]; then
  refused mbdyn "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" \
    "MBDyn not found: put \`mbdyn\` on PATH or set MBDYN=/path/to/mbdyn" PATH=/usr/bin:/bin MBDYN=
else
  echo "mbdyn: skipped, /usr/bin or /bin has an mbdyn"
fi

# --out "" was ignored (results went to runs/<name>); a directory read as an empty scenario.
rc=0; "$PDSIM" run "$SCENARIO" --out "" > "$WORK/out.log" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -qF -- '--out "": an empty value would be ignored' "$WORK/out.log" \
  || { cat "$WORK/out.log"; fail "--out \"\": exit $rc"; }
rc=0; "$PDSIM" run "$WORK" --out "$WORK/dir" > "$WORK/dir.log" 2>&1 || rc=$?
[ $rc -eq 2 ] && grep -qF "cannot read scenario file \`$WORK\`: it is a directory; give a scenario file" "$WORK/dir.log" \
  || { cat "$WORK/dir.log"; fail "a directory as the scenario: exit $rc"; }
echo PASS
