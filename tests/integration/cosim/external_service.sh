# A particle solver started by hand (services { dem { mode: EXTERNAL } }) joins the run with the
# secret file the orchestrator writes for it (mode 0600, removed when the run ends) and gives
# the results of a run that started it itself. Started without the secret, or with a copy other
# users can read, it is refused with exit 2 and what to do.
source "$(dirname "$0")/common.sh"
DEM_SERVE=$(dirname "$PDSIM")/pdsim-dem-serve
sed -e "s|duration: 0.5 .*|duration: 0.1|" "$SCENARIO" > "$WORK/local.pbtxt"
{ cat "$WORK/local.pbtxt"; echo 'services { dem { mode: EXTERNAL } }'; } > "$WORK/external.pbtxt"
"$PDSIM" run "$WORK/local.pbtxt" --out "$WORK/local" > "$WORK/local.log" 2>&1 || { cat "$WORK/local.log"; fail "the local run failed"; }

"$PDSIM" run "$WORK/external.pbtxt" --out "$WORK/run" > "$WORK/run.log" 2>&1 &
orchestrator=$!
external_instructions "$WORK/run.log"
run_id=$RUN_ID secret=$SECRET
[ "$(stat -c %a "$secret")" = 600 ] || fail "$secret has mode $(stat -c %a "$secret"), not 600"

rc=0; "$DEM_SERVE" --service dem-0 --run-id "$run_id" --case 0 > "$WORK/no-secret.log" 2>&1 || rc=$?
cat "$WORK/no-secret.log"
[ $rc -eq 2 ] || fail "a service without the secret exited $rc, not 2"
grep -q "missing --secret-fd N or --secret-file FILE: the run's secret" "$WORK/no-secret.log" || fail "no message about the missing secret"

cp "$secret" "$WORK/open.secret"
chmod 644 "$WORK/open.secret"
rc=0; "$DEM_SERVE" --service dem-0 --run-id "$run_id" --case 0 --secret-file "$WORK/open.secret" > "$WORK/open.log" 2>&1 || rc=$?
cat "$WORK/open.log"
[ $rc -eq 2 ] || fail "a secret file others can read was taken (exit $rc)"
grep -qF -- "--secret-file $WORK/open.secret: has mode 0644: other users can read or change it; chmod 600 $WORK/open.secret" \
  "$WORK/open.log" || fail "no message naming the mode and the fix"

"$DEM_SERVE" --service dem-0 --run-id "$run_id" --case 0 --secret-file "$secret" > "$WORK/dem.log" 2>&1 &
dem=$!
rc=0; wait $orchestrator || rc=$?
dem_rc=0; wait $dem || dem_rc=$?
cat "$WORK/run.log"
[ $rc -eq 0 ] || { cat "$WORK/dem.log"; fail "the run with an external particle solver exited $rc"; }
[ $dem_rc -eq 0 ] || { cat "$WORK/dem.log"; fail "the external particle solver exited $dem_rc"; }
[ ! -e "$secret" ] || fail "$secret is left after the run"
"$COMPARE" "$WORK/local/summary.json" "$WORK/run/summary.json" 0 || fail "the external run's windows differ from the local run's"
echo PASS
