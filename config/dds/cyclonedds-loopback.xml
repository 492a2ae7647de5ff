<?xml version="1.0" encoding="UTF-8"?>
<!-- Binds Cyclone DDS to loopback: without it Cyclone takes the first network interface
     and multicast. Every DDS test uses it (CYCLONEDDS_URI=file://<this file>); so can a
     robot and controller running on one machine. Multicast is off on lo; discovery then
     goes by unicast to the local ports. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
    </General>
  </Domain>
</CycloneDDS>
