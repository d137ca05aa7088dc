# scenarios/mbdyn/sdof-damper.pbtxt (the primary system in MBDyn, LOOSE coupling) against
# scenarios/mbdyn/sdof-reference.pbtxt (the same system as the built-in sdof model, same DEM
# settings, started unloaded as MBDyn is): every window's response RMS within 1%, and the damper's
# dissipation summed over the last 5 windows within 1%.
source "$(dirname "$0")/common.sh"
mbdyn_copy "$SRC/scenarios/mbdyn/sdof.mbd" "$WORK/sdof.mbd"
scenario_copy "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" "$WORK/mbdyn.pbtxt" "$WORK/sdof.mbd"
"$PDSIM" run "$SRC/scenarios/mbdyn/sdof-reference.pbtxt" --out "$WORK/sdof" > "$WORK/sdof.log" 2>&1 \
  || { cat "$WORK/sdof.log"; fail "the sdof run failed"; }
"$PDSIM" run "$WORK/mbdyn.pbtxt" --out "$WORK/mbdyn" > "$WORK/mbdyn.log" 2>&1 \
  || { cat "$WORK/mbdyn.log"; fail "the MBDyn run failed"; }
no_mbdyn_left "$WORK/sdof.mbd"
# windows.csv: column 6 response_rms, 12 damper_dissipation.
paste -d, "$WORK/sdof/windows.csv" "$WORK/mbdyn/windows.csv" | awk -F, '
  NR == 1 { n = NF / 2; printf "%6s %12s %12s %9s %12s %12s %9s\n", "window", "rms sdof", "rms mbdyn", "rel", "diss sdof", "diss mbdyn", "rel"; next }
  { a = $6; b = $(6 + n); da = $12; db = $(12 + n); r = (b - a) / a; rd = da > 0 ? (db - da) / da : 0
    printf "%6d %12.6g %12.6g %9.2e %12.6g %12.6g %9.2e\n", $1, a, b, r, da, db, rd
    if (r > 0.01 || r < -0.01) bad++
    if ($1 >= 5) { sa += da; sb += db } }
  END { rs = (sb - sa) / sa
        printf "damper dissipation, windows 5-9: sdof %.6g J, mbdyn %.6g J, rel %.2e\n", sa, sb, rs
        if (bad > 0) { print "FAIL: " bad " windows differ by more than 1% in RMS"; exit 1 }
        if (rs > 0.01 || rs < -0.01) { print "FAIL: dissipation differs by more than 1%"; exit 1 } }'
[ "$(wc -l < "$WORK/mbdyn/windows.csv")" -eq 11 ] || fail "windows.csv should have 10 rows"
echo PASS
