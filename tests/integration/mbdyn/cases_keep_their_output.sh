# Two cases of one run (a friction study, one after another as MBDyn's socket requires), no
# output_prefix: each case's MBDyn writes its files into that case's results directory
# (OUT/cases/NNN/mbdyn/mbdyn.*), not into one directory for the run; over DDS (`pdsim run`) and
# in one process (`pdsim-coupled`). With an output_prefix P of the user's own, case NNN's files
# are P-case-NNN.*. Argument after common.sh's three: pdsim-coupled.
source "$(dirname "$0")/common.sh"
PDSIM_COUPLED=$4
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/sdof.mbd"
sed -e "s|input_file: \"[^\"]*\"|input_file: \"$WORK/sdof.mbd\"|" \
    -e 's/^control {.*}/control { periods_per_window: 1 windows: 1 study { parameter: FRICTION values: [0.2, 0.3] } concurrent_cases: 1 }/' \
    -e 's/ time_series: true//' "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" > "$WORK/study.pbtxt"
grep -q "values: \[0.2, 0.3\]" "$WORK/study.pbtxt" || fail "could not add the study to the scenario"
! grep -q output_prefix "$WORK/study.pbtxt" || fail "the scenario sets output_prefix: this test is about the default"
"$PDSIM" run "$WORK/study.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 \
  || { cat "$WORK/run.log"; fail "the two-case MBDyn run failed"; }
no_mbdyn_left "$WORK/sdof.mbd"
"$PDSIM_COUPLED" "$WORK/study.pbtxt" --out "$WORK/inproc" > "$WORK/inproc.log" 2>&1 \
  || { cat "$WORK/inproc.log"; fail "the two-case MBDyn run in one process failed"; }
no_mbdyn_left "$WORK/sdof.mbd"
for run in run inproc; do
  for c in 000 001; do
    d=$WORK/$run/cases/$c/mbdyn
    for f in mbdyn.log mbdyn.stdout; do [ -s "$d/$f" ] || fail "$run, case $c: $d/$f is missing or empty"; done
    [ -e "$d/mbdyn.out" ] || fail "$run, case $c: $d/mbdyn.out is missing"  # empty: pdsim ends MBDyn first
    echo "$run, case $c: $(ls "$d" | tr '\n' ' ')"
  done
  [ ! -e "$WORK/$run/mbdyn" ] || fail "a run-level $WORK/$run/mbdyn was written as well"
done
sed "s|input_file: \"[^\"]*\"|& output_prefix: \"$WORK/own/beam\"|" "$WORK/study.pbtxt" > "$WORK/own.pbtxt"
grep -q "output_prefix: \"$WORK/own/beam\"" "$WORK/own.pbtxt" || fail "could not set output_prefix"
"$PDSIM" run "$WORK/own.pbtxt" --out "$WORK/own-run" > "$WORK/own.log" 2>&1 \
  || { cat "$WORK/own.log"; fail "the two-case MBDyn run with an output_prefix failed"; }
no_mbdyn_left "$WORK/sdof.mbd"
for c in 000 001; do
  [ -s "$WORK/own/beam-case-$c.log" ] || fail "output_prefix, case $c: $WORK/own/beam-case-$c.log is missing or empty"
done
[ ! -e "$WORK/own/beam.log" ] || fail "a case wrote to the shared prefix $WORK/own/beam"
echo "output_prefix: $(ls "$WORK/own" | tr '\n' ' ')"
echo PASS
