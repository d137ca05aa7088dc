# With the default (loopback) DDS configuration every socket of the run's processes, the
# orchestrator, both services and an attached monitor, is bound to 127.0.0.1: none listens on
# 0.0.0.0 or ::, where the network could reach it. And the programs they start get none of their
# sockets: the services hold no socket of the orchestrator's, and gnuplot (from the orchestrator)
# and MBDyn (from the adapter) get descriptors 0, 1 and 2 only (a stand-in for each prints what
# it was given).
source "$(dirname "$0")/common.sh"
LISTER=$6

# socket_inodes PID: the inodes of PID's sockets, one per line.
socket_inodes() {
  for fd in /proc/$1/fd/*; do readlink "$fd"; done 2>/dev/null | sed -n 's/^socket:\[\([0-9]*\)\]$/\1/p' | sort -u
}

# sockets_of PID: "PROTO LOCAL_ADDRESS" (hex, as /proc/net has it) of each inet socket of PID.
sockets_of() {
  local inodes
  inodes=" $(socket_inodes "$1" | tr '\n' ' ') "
  for proto in udp udp6 tcp tcp6; do
    awk -v proto=$proto -v want="$inodes" 'NR > 1 && index(want, " " $10 " ") { print proto, $2 }' /proc/$1/net/$proto
  done
}

# check_loopback NAME PID: at least two sockets (DDS's), each on 127.0.0.1 (or ::1).
check_loopback() {
  local list deadline=$((SECONDS + 20))
  until list=$(sockets_of "$2") && [ "$(grep -c . <<< "$list")" -ge 2 ]; do
    [ $SECONDS -lt $deadline ] || fail "$1 (pid $2) holds no DDS sockets (test is void)"
    sleep 0.2
  done
  echo "$1 (pid $2):"; sed 's/^/  /' <<< "$list"
  awk '{ split($2, a, ":"); if (a[1] != "0100007F" && a[1] != "00000000000000000000000001000000") bad = 1 }
       END { exit bad }' <<< "$list" || fail "$1 (pid $2) has a socket not bound to 127.0.0.1: $list"
}

mkdir -p "$WORK/bin"
ln -s "$LISTER" "$WORK/bin/gnuplot"
PATH="$WORK/bin:$PATH" "$PDSIM" run "$SCENARIO" --out "$WORK/run" > "$WORK/run.log" 2>&1 &
orchestrator=$!
dem=$(child_pid "$WORK/run.log" dem-0)
adapter=$(child_pid "$WORK/run.log" adapter-sdof)
wait_rows "$WORK/run/windows.csv" 1 60
run_id=$(sed -n 's/^run \([^ ]*\): scenario.*/\1/p' "$WORK/run.log")
"$PDSIM" monitor --run "$run_id" --timeout 120 > "$WORK/monitor.log" 2>&1 &
monitor=$!
check_loopback orchestrator $orchestrator
check_loopback dem-0 "$dem"
check_loopback adapter-sdof "$adapter"
check_loopback monitor $monitor
# A service has sockets of its own only, none inherited from the orchestrator.
for pid in "$dem" "$adapter"; do
  shared=$(comm -12 <(socket_inodes $orchestrator) <(socket_inodes "$pid") | tr '\n' ' ')
  [ -z "$shared" ] || fail "service pid $pid holds the orchestrator's sockets (inodes $shared)"
done
rc=0; wait $orchestrator || rc=$?
wait $monitor || true
[ $rc -eq 0 ] || { cat "$WORK/run.log"; fail "the run exited $rc"; }
echo "gnuplot got: $(head -1 "$WORK/run/plots/gnuplot.log")"
grep -qx "fds 0 1 2" "$WORK/run/plots/gnuplot.log" || fail "gnuplot inherited more than 0 1 2 from the orchestrator"

# MBDyn's stand-in: the adapter starts it once the packing settled, holding its DDS sockets. It
# is no MBDyn, so the run fails; what it printed is in MBDyn's stdout file.
sed 's|path, "[^"]*"|path, "/tmp/pdsim-fd-test-'$$'.sock"|' "$SRC/scenarios/mbdyn/sdof.mbd" > "$WORK/sdof.mbd"
sed -e "s|input_file: \"[^\"]*\"|input_file: \"$WORK/sdof.mbd\" output_prefix: \"$WORK/mbdyn/mbdyn\"|" \
    "$SRC/scenarios/mbdyn/sdof-damper.pbtxt" > "$WORK/mbdyn.pbtxt"
rc=0; MBDYN=$LISTER timeout 120 "$PDSIM" run "$WORK/mbdyn.pbtxt" --out "$WORK/mbdyn-run" > "$WORK/mbdyn.log" 2>&1 || rc=$?
[ -f "$WORK/mbdyn/mbdyn.stdout" ] || { cat "$WORK/mbdyn.log"; fail "the adapter never started MBDyn's stand-in (exit $rc)"; }
echo "MBDyn got: $(head -1 "$WORK/mbdyn/mbdyn.stdout")"
grep -qx "fds 0 1 2" "$WORK/mbdyn/mbdyn.stdout" || fail "MBDyn inherited more than 0 1 2 from the adapter"
echo PASS
