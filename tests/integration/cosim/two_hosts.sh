# Two hosts, each a network namespace of its own joined by a veth pair (10.231.N.1 and .2, no
# other interface but their loopback): the orchestrator and the structure on one, the particle
# solver (started there by hand, services.dem.mode EXTERNAL) on the other, over the unicast
# configuration of deploy/dds/unicast.sh with DDS Security on (a host identity each). The run
# gives the results of a run on one host. Needs root (ip netns); skips (77) without.
source "$(dirname "$0")/common.sh"
DEM_SERVE=$(dirname "$PDSIM")/pdsim-dem-serve
[ "$(id -u)" = 0 ] && command -v ip > /dev/null || { echo "SKIP: needs root and ip (network namespaces)"; exit 77; }
net=$(( ($$ % 200) + 20 ))
A=pdsim-a-$$ B=pdsim-b-$$
cleanup() { ip netns del "$A" 2> /dev/null || true; ip netns del "$B" 2> /dev/null || true; }
trap cleanup EXIT
ip netns add "$A" && ip netns add "$B" || { echo "SKIP: cannot make network namespaces here"; exit 77; }
ip link add "va$$" type veth peer name "vb$$"
ip link set "va$$" netns "$A"; ip link set "vb$$" netns "$B"
ip -n "$A" addr add "10.231.$net.1/24" dev "va$$"; ip -n "$B" addr add "10.231.$net.2/24" dev "vb$$"
for ns in "$A" "$B"; do ip -n "$ns" link set lo up; done
ip -n "$A" link set "va$$" up; ip -n "$B" link set "vb$$" up
peers=(--peer "10.231.$net.1" --peer "10.231.$net.2")
bash "$SRC/deploy/dds/unicast.sh" --interface "va$$" "${peers[@]}" > "$WORK/a.xml"
bash "$SRC/deploy/dds/unicast.sh" --interface "vb$$" "${peers[@]}" > "$WORK/b.xml"
SECURITY=$SRC/deploy/dds/security.sh
bash "$SECURITY" init "$WORK/keys" > /dev/null
bash "$SECURITY" add-host "$WORK/keys" host-a --base "$WORK/a.xml" > /dev/null
bash "$SECURITY" add-host "$WORK/keys" host-b --base "$WORK/b.xml" > /dev/null

sed -e "s|duration: 0.5 .*|duration: 0.1|" "$SCENARIO" > "$WORK/local.pbtxt"
{ cat "$WORK/local.pbtxt"; echo 'services { dem { mode: EXTERNAL } }'; } > "$WORK/external.pbtxt"
"$PDSIM" run "$WORK/local.pbtxt" --out "$WORK/local" > "$WORK/local.log" 2>&1 || { cat "$WORK/local.log"; fail "the one-host run failed"; }

ip netns exec "$A" "$PDSIM" run "$WORK/external.pbtxt" --out "$WORK/run" \
  --dds-config "$WORK/keys/hosts/host-a/dds.xml" > "$WORK/run.log" 2>&1 &
orchestrator=$!
external_instructions "$WORK/run.log"
run_id=$RUN_ID secret=$SECRET
ip netns exec "$B" "$DEM_SERVE" --service dem-0 --run-id "$run_id" --case 0 --secret-file "$secret" \
  --dds-config "$WORK/keys/hosts/host-b/dds.xml" > "$WORK/dem.log" 2>&1 &
dem=$!
rc=0; wait $orchestrator || rc=$?
dem_rc=0; wait $dem || dem_rc=$?
cat "$WORK/run.log"
[ $rc -eq 0 ] || { cat "$WORK/dem.log"; fail "the two-host run exited $rc"; }
[ $dem_rc -eq 0 ] || { cat "$WORK/dem.log"; fail "the particle solver on host b exited $dem_rc"; }
"$COMPARE" "$WORK/local/summary.json" "$WORK/run/summary.json" 0 || fail "the two-host run's windows differ from the one-host run's"
echo PASS
