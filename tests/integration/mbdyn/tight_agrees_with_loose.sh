# MBDyn TIGHT with the particles repeating each interval (docs/cosim.md, repeat-step protocol) on
# scenarios/mbdyn/sdof-damper.pbtxt, against the same run in LOOSE:
#  * TIGHT converges: every step settles within tight_max_iterations (the run completes) and the
#    particles really ran steps again (more than one particle run per step, from the adapter log);
#  * every window's response RMS within 1% of LOOSE's, the damper's dissipation over windows 5-9
#    within 2% (measured on 2 cores: 0.3% and 0.4%; the bed is chaotic, hence the margin);
#  * TIGHT over DDS equals TIGHT in one process (pdsim-coupled) to 1e-12 on every window field.
# Arguments after common.sh's three: pdsim-coupled, cosim_compare_summaries.
source "$(dirname "$0")/common.sh"
PDSIM_COUPLED=$4 COMPARE=$5
tight_copy() {  # tight_copy MBD_OUT PBTXT_OUT SOCKET
  sed -e "s|path, \"[^\"]*\"|path, \"$3\"|" -e 's|coupling, loose,|coupling, tight,|' "$SRC/scenarios/mbdyn/sdof.mbd" > "$1"
  grep -q "coupling, tight," "$1" || fail "could not make $1 tight"
  scenario_copy "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" "$2.tmp" "$1"
  sed -e 's|coupling: LOOSE|coupling: TIGHT|' -e 's/ time_series: true//' "$2.tmp" > "$2"
}
tight_copy "$WORK/tight.mbd" "$WORK/tight.pbtxt" "$SOCK"
tight_copy "$WORK/inproc.mbd" "$WORK/inproc.pbtxt" "$SOCK.b"
trap 'rm -f "$SOCK" "$SOCK.b"' EXIT
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/loose.mbd"
scenario_copy "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" "$WORK/loose.tmp" "$WORK/loose.mbd"
sed -e 's/ time_series: true//' "$WORK/loose.tmp" > "$WORK/loose.pbtxt"

"$PDSIM_COUPLED" "$WORK/inproc.pbtxt" --out "$WORK/inproc" > "$WORK/inproc.log" 2>&1 &
inproc=$!
"$PDSIM" run "$WORK/tight.pbtxt" --out "$WORK/tight" > "$WORK/tight.log" 2>&1 || { cat "$WORK/tight.log"; fail "the TIGHT run failed"; }
"$PDSIM" run "$WORK/loose.pbtxt" --out "$WORK/loose" > "$WORK/loose.log" 2>&1 || { cat "$WORK/loose.log"; fail "the LOOSE run failed"; }
wait $inproc || { cat "$WORK/inproc.log"; fail "the in-process TIGHT run failed"; }
no_mbdyn_left "$WORK/tight.mbd"
no_mbdyn_left "$WORK/inproc.mbd"

runs=$(grep -o 'TIGHT: [0-9]* steps, [0-9]* particle runs ([0-9.]* per step, at most [0-9]*)' "$WORK/tight.log") \
  || { cat "$WORK/tight.log"; fail "no TIGHT summary line in the adapter's log"; }
echo "$runs"
echo "$runs" | awk '{ if (!($4 + 0 > $2 + 0)) exit 1 }' || fail "the particles ran no step twice"

# windows.csv: column 6 response_rms, 12 damper_dissipation.
paste -d, "$WORK/loose/windows.csv" "$WORK/tight/windows.csv" | awk -F, '
  NR == 1 { n = NF / 2; printf "%6s %12s %12s %9s %12s %12s\n", "window", "rms loose", "rms tight", "rel", "diss loose", "diss tight"; next }
  { a = $6; b = $(6 + n); r = (b - a) / a
    printf "%6d %12.6g %12.6g %9.2e %12.6g %12.6g\n", $1, a, b, r, $12, $(12 + n)
    if (r > 0.01 || r < -0.01) bad++
    if ($1 >= 5) { sa += $12; sb += $(12 + n) } }
  END { rs = (sb - sa) / sa
        printf "damper dissipation, windows 5-9: loose %.6g J, tight %.6g J, rel %.2e\n", sa, sb, rs
        if (bad > 0) { print "FAIL: " bad " windows differ by more than 1% in RMS"; exit 1 }
        if (rs > 0.02 || rs < -0.02) { print "FAIL: dissipation differs by more than 2%"; exit 1 } }'
[ "$(wc -l < "$WORK/tight/windows.csv")" -eq 11 ] || fail "windows.csv should have 10 rows"
"$COMPARE" "$WORK/inproc/summary.json" "$WORK/tight/summary.json" 1e-12 || fail "TIGHT over DDS differs from TIGHT in one process"
echo PASS
