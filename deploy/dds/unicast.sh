#!/usr/bin/env bash
# A Cyclone DDS configuration for pdsim across hosts, unicast only: one host's file, on stdout.
#
#   deploy/dds/unicast.sh --interface IF --peer ADDRESS [--peer ADDRESS ...] > FILE
#
# IF: the network interface the run's traffic goes over on this host (`ip -br addr` lists them),
# named so that no other interface is used. Each --peer: the address of a host of the
# deployment on that network, this host's own included (discovery is unicast to each peer's
# participant ports, and processes on one host find each other the same way). Multicast stays
# off; each process takes the first free participant index, up to 63 a host (the orchestrator,
# its services, monitors and more runs beside them). Give every host the same list; start pdsim
# with `--dds-config FILE` (or CYCLONEDDS_URI=file://FILE); deploy/dds/security.sh add-host
# --base FILE adds DDS Security to it. The loopback configuration (loopback.xml) stays the default.
set -euo pipefail
die() { echo "unicast.sh: $*" >&2; exit 2; }
interface="" peers=()
while [ $# -gt 0 ]; do
  case "$1" in
    --interface) [ $# -ge 2 ] || die "--interface needs a name, e.g. --interface eth0"; interface=$2; shift 2 ;;
    --peer) [ $# -ge 2 ] || die "--peer needs an address, e.g. --peer 10.0.0.2"; peers+=("$2"); shift 2 ;;
    *) die "unknown argument \`$1\`; usage: unicast.sh --interface IF --peer ADDRESS [--peer ADDRESS ...]" ;;
  esac
done
[ -n "$interface" ] || die "missing --interface IF: the interface the run's traffic goes over (ip -br addr lists them)"
[[ "$interface" =~ ^[A-Za-z0-9._-]+$ ]] || die "--interface $interface: an interface name is letters, digits, dots, dashes and underscores"
[ ${#peers[@]} -gt 0 ] || die "missing --peer ADDRESS: give every host of the deployment, this one included"
for p in "${peers[@]}"; do
  [[ "$p" =~ ^[0-9]{1,3}(\.[0-9]{1,3}){3}$ || "$p" =~ ^[A-Za-z0-9][A-Za-z0-9.-]*$ ]] \
    || die "--peer $p: give an IPv4 address or a host name, e.g. --peer 10.0.0.2"
done
cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- pdsim across hosts (deploy/dds/unicast.sh --interface $interface${peers[*]/#/ --peer }): unicast discovery to the
     peers below, multicast off, the traffic on $interface only. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="$interface"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
XML
for p in "${peers[@]}"; do echo "        <Peer address=\"$p\"/>"; done
cat <<XML
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
