# DDS Security (deploy/dds/security.sh): a run with each process authenticated, its permissions
# checked and its data encrypted gives the numbers of the plain run; a monitor with a monitor's
# identity (subscribe only) follows it, a plain one hears nothing of it; permissions signed by
# the identity CA instead of the permissions CA are refused before anything runs; bad arguments
# to the script exit 2 naming them.
source "$(dirname "$0")/common.sh"
SECURITY=$SRC/deploy/dds/security.sh
bash "$SECURITY" init "$WORK/keys" > /dev/null
bash "$SECURITY" add-host "$WORK/keys" localhost > /dev/null
bash "$SECURITY" add-host "$WORK/keys" watcher --role monitor > /dev/null
[ "$(cmp -s "$WORK/keys/identity_ca.pem" "$WORK/keys/permissions_ca.pem"; echo $?)" = 1 ] || fail "one CA for identities and permissions"
SECURE=$WORK/keys/hosts/localhost/dds.xml

"$PDSIM" run "$SCENARIO" --out "$WORK/plain" > "$WORK/plain.log" 2>&1 || { cat "$WORK/plain.log"; fail "the plain run failed"; }
"$PDSIM" run "$SCENARIO" --out "$WORK/secure" --dds-config "$SECURE" > "$WORK/secure.log" 2>&1 &
orchestrator=$!
wait_rows "$WORK/secure/windows.csv" 1 60
run_id=$(sed -n 's/^run \([^:]*\): scenario.*/\1/p' "$WORK/secure.log")
watched=0; "$PDSIM" monitor --run "$run_id" --timeout 60 --dds-config "$WORK/keys/hosts/watcher/dds.xml" > "$WORK/watcher.log" 2>&1 &
watcher=$!
outsider=0; "$PDSIM" monitor --run "$run_id" --timeout 4 > "$WORK/outsider.log" 2>&1 || outsider=$?
rc=0; wait $orchestrator || rc=$?
wait $watcher || watched=$?
[ $rc -eq 0 ] || { cat "$WORK/secure.log"; fail "the secured run exited $rc"; }
"$COMPARE" "$WORK/plain/summary.json" "$WORK/secure/summary.json" 1e-12
[ $watched -eq 0 ] && grep -q "run $run_id: DONE" "$WORK/watcher.log" || { cat "$WORK/watcher.log"; fail "the monitor with a monitor's identity did not follow the run"; }
cat "$WORK/outsider.log"
[ $outsider -ne 0 ] && ! grep -q "dem-0" "$WORK/outsider.log" || fail "a monitor without credentials heard the secured run"

# Permissions signed by the wrong CA: refused when the first participant is made.
cp -r "$WORK/keys" "$WORK/forged"
host=$WORK/forged/hosts/localhost
openssl smime -sign -text -in "$host/permissions.xml" -out "$host/permissions.p7s" \
  -signer "$WORK/forged/identity_ca.pem" -inkey "$WORK/forged/identity_ca.key"
sed -i "s#$WORK/keys/#$WORK/forged/#g" "$host/dds.xml"
rc=0; "$PDSIM" run "$SCENARIO" --out "$WORK/forged-run" --dds-config "$host/dds.xml" > "$WORK/forged.log" 2>&1 || rc=$?
cat "$WORK/forged.log"
[ $rc -ne 0 ] || fail "a run with forged permissions ran"
grep -q "validating local permissions" "$WORK/forged.log" || fail "the refusal does not say it was the permissions"
! grep -q "started dem-0" "$WORK/forged.log" || fail "a service was started"

# The script's own errors.
expect_error() {  # expect_error PATTERN ARGS...
  local pattern=$1; shift
  local rc=0; bash "$SECURITY" "$@" > "$WORK/err.txt" 2>&1 || rc=$?
  [ $rc -eq 2 ] && grep -q -- "$pattern" "$WORK/err.txt" || { cat "$WORK/err.txt"; fail "security.sh $*: exit $rc"; }
}
expect_error "already holds a deployment's keys" init "$WORK/keys"
expect_error "has no identity CA: make the deployment first" add-host "$WORK/none" h1
expect_error "host name \`bad/name\`: use letters" add-host "$WORK/keys" bad/name
expect_error "host localhost was added before" add-host "$WORK/keys" localhost
expect_error "\-\-role writer: use service" add-host "$WORK/keys" h2 --role writer
expect_error "\-\-days 0: give a whole number" init "$WORK/other" --days 0
echo PASS
