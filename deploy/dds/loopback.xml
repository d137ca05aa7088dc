<?xml version="1.0" encoding="UTF-8"?>
<!-- pdsim's default Cyclone DDS configuration (0.10): loopback only.
     Every packet goes to 127.0.0.1: the only interface is lo, multicast is off (so SPDP
     discovery is unicast to the peer below), and each process takes the first free
     participant index so that peers find each other by port on one host.
     For several hosts pass another file with --dds-config FILE or CYCLONEDDS_URI. -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- SO_DONTROUTE: even a misdirected packet is never handed to a gateway. -->
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Room for ~30 processes (DEM, adapters, orchestrator, monitor, parallel test suites):
           unicast discovery probes the ports of indices 0..MaxAutoParticipantIndex. -->
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
