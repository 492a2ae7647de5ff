<?xml version="1.0" encoding="UTF-8"?>
<!-- Binds Cyclone DDS to loopback: without it Cyclone takes the first network interface
     and multicast. Every DDS test uses it (CYCLONEDDS_URI=file://<this file>); so can a
     robot and controller running on one machine.
     `lo` has no MULTICAST flag here, so Cyclone runs without multicast. Cyclone participants
     still find each other, but another vendor's participant that joins later (a ROS 2 node on
     Fast DDS) would wait for Cyclone's next periodic announcement, seconds away: the unicast
     peer below (with well-known ports: ParticipantIndex auto) announces to 127.0.0.1 at once,
     and answers a newcomer's own unicast announcement immediately. The other fix is
     `ip link set lo multicast on` (as root), which makes multicast discovery work on lo. -->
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
