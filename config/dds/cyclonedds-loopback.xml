<?xml version="1.0" encoding="UTF-8"?>
<!-- Binds Cyclone DDS to loopback: without it Cyclone takes the first network interface
     and multicast. Every DDS test uses it (CYCLONEDDS_URI=file://<this file>); so can a
     robot and controller running on one machine.
     `lo` has no MULTICAST flag here, so Cyclone runs without multicast. The unicast peer (with
     well-known ports: ParticipantIndex auto) has Cyclone announce itself to 127.0.0.1 and answer
     another vendor's unicast announcement there, so a ROS 2 node on Fast DDS that joins later
     finds it (docs/dds.md: that node must use 127.0.0.1 too, e.g. ROS_AUTOMATIC_DISCOVERY_RANGE=
     LOCALHOST). The other fix is `ip link set lo multicast on` (as root). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
