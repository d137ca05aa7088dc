# A disk that fills during a run (README, exit codes): `pdsim-dem run` and `pdsim run` on a small
# tmpfs stop at the first write that fails, with exit 2 and a message naming the file and the
# error; what they wrote before stays whole: CSV rows complete, no empty or half-written
# files, the previous checkpoint intact (a restart or resume from a copy of it gives the
# undisturbed numbers), summary.json valid JSON and in step with windows.csv.
#
# Needs root (mount); skips (exit 77) otherwise or where mounting a tmpfs is not allowed. The
# tmpfs sizes are set for the files of these scenes as they are: the runs must fail part way
# (both checked); a change that makes them write much more or less needs new sizes here.
umount "$5/mnt" 2>/dev/null || true  # left mounted by a run that was killed
source "$(dirname "$0")/common.sh"
DEM=$6
[ "$(id -u)" = 0 ] || { echo "SKIP: mounting a tmpfs needs root (this test runs as uid $(id -u))"; exit 77; }
MNT=$WORK/mnt
mkdir -p "$MNT"
mount -t tmpfs -o size=200k tmpfs "$MNT" 2>"$WORK/mount.log" || { cat "$WORK/mount.log"; echo "SKIP: cannot mount a tmpfs here"; exit 77; }
trap 'umount "$MNT" 2>/dev/null || umount -l "$MNT" 2>/dev/null || true' EXIT

# Every CSV line has the header's number of fields, each a number: no row cut in half.
whole_csv() {
  python3 - "$@" <<'EOF'
import sys
for path in sys.argv[1:]:
    lines = open(path).read().split("\n")
    assert lines[-1] == "", f"{path} does not end with a whole line"
    width = len(lines[0].split(","))
    for n, line in enumerate(lines[1:-1], 2):
        fields = line.split(",")
        assert len(fields) == width, f"{path}:{n}: {len(fields)} fields, the header has {width}"
        [float(f) for f in fields]
    print(f"{path}: {len(lines) - 2} whole rows")
EOF
}
no_half_files() {  # no aside file left, nothing empty
  local left
  left=$(find "$1" \( -name '*.part[0-9]*' -o -type f -size 0 \) -print)
  [ -z "$left" ] || fail "left behind: $left"
}

# --- pdsim-dem: 27 grains, a VTK snapshot every 2 ms, a checkpoint every 10 ms, for 1 s ---
cat > "$WORK/box.pbtxt" <<'EOF'
name: "full-disk-box"
material { name: "glass" density: 2500 youngs_modulus: 1e8 poisson_ratio: 0.25 }
interaction { material_a: "glass" material_b: "glass" restitution: 0.7 friction: 0.4 }
interaction { material_a: "glass" material_b: "wall" restitution: 0.7 friction: 0.4 }
contact { normal: HERTZ tangential: MINDLIN }
gravity { z: -9.81 }
body { name: "box" motion { translation { axis { z: 1 } amplitude: 0.002 frequency: 20 } }
       cavity { name: "b" box { half_extents { x: 0.01 y: 0.01 z: 0.01 } } } }
particles { name: "g" cavity: "b" material: "glass" radius: 0.002 count: 27 packing { seed: 3 } probes: [0, 13] }
duration: 1
outputs { interval: 0.001 vtk_interval: 0.002 checkpoint_interval: 0.01 }
EOF
rc=0; "$DEM" run "$WORK/box.pbtxt" --out "$MNT/dem" --quiet > "$WORK/dem.log" 2>&1 || rc=$?
cat "$WORK/dem.log"
[ $rc -eq 2 ] || fail "pdsim-dem on a full disk exited $rc, not 2"
grep -Eq "cannot write $MNT/dem/[a-z/_0-9.]+: No space left on device; the run stopped at t = " "$WORK/dem.log" ||
  fail "pdsim-dem does not name the file and the error"
whole_csv "$MNT/dem/energy.csv" "$MNT/dem/wrench.csv" "$MNT/dem/particles.csv"
no_half_files "$MNT/dem"
[ "$(ls "$MNT/dem/vtk" | wc -l)" -ge 5 ] || fail "the disk filled before 5 snapshots: make the tmpfs larger"
if [ -f "$MNT/dem/summary.json" ]; then
  python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert not s['completed'] and 'No space left' in s['stopped_because']" \
    "$MNT/dem/summary.json" || fail "pdsim-dem's summary.json is not a valid record of the stop"
fi
# The checkpoint is the last good one, whole: a restart from it runs to the end.
"$DEM" run "$WORK/box.pbtxt" --out "$WORK/dem-restart" --quiet --restart "$MNT/dem/checkpoint.bin" > "$WORK/restart.log" 2>&1 ||
  { cat "$WORK/restart.log"; fail "the checkpoint left on the full disk does not restart"; }
echo "pdsim-dem: exit 2, files whole, the checkpoint restarts"

# --- pdsim run: sdof-damper with 60 balls (10 windows) into 56 kB ---
umount "$MNT"
mount -t tmpfs -o size=56k tmpfs "$MNT" || fail "cannot mount the second tmpfs"
S=$WORK/sdof.pbtxt
sed -e 's/count: 150/count: 60/' -e 's/time_series: true/time_series: false/' "$SCENARIO" > "$S"
"$PDSIM" run "$S" --out "$WORK/full" > "$WORK/full.log" 2>&1 || { cat "$WORK/full.log"; fail "the undisturbed run failed"; }
rc=0; "$PDSIM" run "$S" --out "$MNT/run" > "$WORK/run.log" 2>&1 || rc=$?
grep -v "QoS" "$WORK/run.log" | grep -v "^window " || true
[ $rc -eq 2 ] || fail "pdsim run on a full disk exited $rc, not 2"
grep -Eq "run failed: (dem-0 failed at coupling step [0-9]+: |adapter-sdof failed at coupling step [0-9]+: )?cannot write $MNT/run/[a-z/_0-9.-]+: No space left on device" \
  "$WORK/run.log" || fail "pdsim run does not name the file and the error"
python3 - "$MNT/run/summary.json" "$MNT/run/windows.csv" <<'EOF' || fail "summary.json is not a valid record in step with windows.csv"
import json, sys
s = json.load(open(sys.argv[1]))
rows = len(open(sys.argv[2]).read().splitlines()) - 1
windows = len(s.get("window", []))
assert not s["completed"] and "No space left on device" in s["stoppedBecause"], s.get("stoppedBecause")
assert windows == rows, f"summary.json has {windows} windows, windows.csv {rows}"
assert 1 <= windows < 10, f"{windows} windows: the disk did not fill part way (change the tmpfs size)"
print(f"summary.json: {windows} windows, as windows.csv; stopped: {s['stoppedBecause']}")
EOF
whole_csv "$MNT/run/windows.csv"
no_half_files "$MNT/run/checkpoints"
# The last committed checkpoint is whole: a copy of the run resumes to the undisturbed numbers.
cp -a "$MNT/run" "$WORK/copy"
"$PDSIM" run --resume "$WORK/copy" > "$WORK/resume.log" 2>&1 || { cat "$WORK/resume.log"; fail "the copy does not resume"; }
grep "resumed at window" "$WORK/resume.log"
cmp "$WORK/full/windows.csv" "$WORK/copy/windows.csv" || fail "the resumed windows differ from the undisturbed run's"
echo "PASS (both stop with exit 2 naming the file; files whole; the checkpoints restart and resume)"
