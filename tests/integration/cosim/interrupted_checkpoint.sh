# An interrupt while the orchestrator waits for a window's checkpoint (docs/cosim.md, Resume):
# the window that just finished is in summary.json and windows.csv alike; a corrupt checkpoint
# (a flipped bit; a forged cavity index with valid checksums) is refused by `pdsim run --resume`
# with exit 2 naming the file and what is wrong; the good checkpoint resumes to the numbers of an
# undisturbed run, bit for bit.
#
# The moment is made, not raced: the particle solver writes its checkpoint of window 3 into
# `w00003.dem-0.ckpt.part<its pid>`, and the test puts a FIFO there first. Its open() then waits,
# with window 2 finished, until the orchestrator (waiting for that file) is interrupted.
source "$(dirname "$0")/common.sh"
EDIT=$(dirname "$0")/checkpoint_edit.py

S=$WORK/scenario.pbtxt  # sdof-damper with 60 balls: 10 windows of one period
sed -e 's/count: 150/count: 60/' -e 's/time_series: true/time_series: false/' "$SCENARIO" > "$S"
grep -q "count: 60" "$S" || fail "the test scenario was not made"
"$PDSIM" run "$S" --out "$WORK/full" > "$WORK/full.log" 2>&1 || { cat "$WORK/full.log"; fail "the undisturbed run failed"; }

"$PDSIM" run "$S" --out "$WORK/part" > "$WORK/part.log" 2>&1 &
orchestrator=$!
dem=$(child_pid "$WORK/part.log" dem-0)
mkdir -p "$WORK/part/checkpoints"
mkfifo "$WORK/part/checkpoints/w00003.dem-0.ckpt.part$dem"
deadline=$((SECONDS + 90))
until [ -f "$WORK/part/checkpoints/w00003.adapter-sdof.ckpt" ]; do  # the structure took the command
  [ $SECONDS -lt $deadline ] || { kill -9 $orchestrator; cat "$WORK/part.log"; fail "window 3's checkpoint was never asked for"; }
  sleep 0.1
done
sleep 0.3
kill -INT $orchestrator
rc=0; wait $orchestrator || rc=$?
rm -f "$WORK/part/checkpoints/w00003.dem-0.ckpt.part$dem"
[ $rc -eq 1 ] || { cat "$WORK/part.log"; fail "the interrupted run exited $rc, not 1"; }
grep -q "interrupted by signal 2" "$WORK/part.log" || { cat "$WORK/part.log"; fail "the run does not say it was interrupted"; }

# recorded DIR: "N M", the windows in DIR/windows.csv and in DIR/summary.json.
recorded() {
  echo "$(($(wc -l < "$1/windows.csv") - 1)) $(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['window']))" "$1/summary.json")"
}
# Both files hold windows 0, 1 and 2, the last one finished while window 3's checkpoint was awaited.
both=$(recorded "$WORK/part")
echo "after the interrupt: windows.csv and summary.json hold $both windows"
[ "$both" = "3 3" ] || fail "windows.csv and summary.json hold $both windows, not 3 and 3 (the interrupt came in window 3's checkpoint)"
head -4 "$WORK/full/windows.csv" | cmp - "$WORK/part/windows.csv" || fail "the recorded windows differ from the undisturbed run's"

# A flipped bit in the particle solver's checkpoint: refused before anything starts.
ckpt=checkpoints/w00002.dem-0.ckpt
cp -a "$WORK/part" "$WORK/flipped"
python3 - "$WORK/flipped/$ckpt" <<'EOF'
import sys
b = bytearray(open(sys.argv[1], "rb").read())
b[len(b) // 2] ^= 0x08
open(sys.argv[1], "wb").write(b)
EOF
rc=0; "$PDSIM" run --resume "$WORK/flipped" > "$WORK/flipped.log" 2>&1 || rc=$?
cat "$WORK/flipped.log"
[ $rc -eq 2 ] || fail "--resume with a flipped bit exited $rc, not 2"
grep -q "$WORK/flipped/$ckpt: checksum mismatch: the file is corrupt or truncated; remove $WORK/flipped/checkpoints to run the case from its start" \
  "$WORK/flipped.log" || fail "the message does not name the file and the checksum"
! grep -q "started dem-0" "$WORK/flipped.log" || fail "services were started for a corrupt checkpoint"

# A cavity index of -1 with valid checksums: the particle solver refuses it; the case fails
# cleanly with the reason (no signal 11), exit 2.
cp -a "$WORK/part" "$WORK/forged"
python3 "$EDIT" "$WORK/forged/$ckpt" cavity -1
rc=0; "$PDSIM" run --resume "$WORK/forged" > "$WORK/forged.log" 2>&1 || rc=$?
cat "$WORK/forged.log"
[ $rc -eq 2 ] || fail "--resume with a forged cavity index exited $rc, not 2"
grep -Eq "dem-0 failed at coupling step [0-9]+: $WORK/forged/$ckpt: particle [0-9]+'s cavity index -1 is out of range 0..0" \
  "$WORK/forged.log" || fail "the message does not name the file and the cavity index"
! grep -q "signal" "$WORK/forged.log" || fail "a service died by a signal"
# The failed resume keeps the windows of its checkpoint (0 and 1) in both files.
both=$(recorded "$WORK/forged")
[ "$both" = "2 2" ] || fail "after the failed resume windows.csv and summary.json hold $both windows, not 2 and 2"

# The good checkpoint: the run resumes at window 2 and ends as the undisturbed one did.
"$PDSIM" run --resume "$WORK/part" > "$WORK/resume.log" 2>&1 || { cat "$WORK/resume.log"; fail "the resumed run failed"; }
grep -q "resumed at window 2 " "$WORK/resume.log" || { cat "$WORK/resume.log"; fail "not resumed at window 2"; }
cmp "$WORK/full/windows.csv" "$WORK/part/windows.csv" || fail "windows.csv differs from the undisturbed run's"
"$COMPARE" "$WORK/full/summary.json" "$WORK/part/summary.json" 0 || fail "the summary's windows differ"
echo "PASS (interrupt in the checkpoint wait: 3 windows in both files; corrupt checkpoints refused with exit 2; resume bit for bit)"
