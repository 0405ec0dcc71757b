<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS joining a swarm that runs with --transport lan: the swarm's
  processes use UDP on every interface and the standard multicast discovery
  (SPDP to 239.255.0.1, port 7400 + 250 d), which is also Cyclone's default.
  Only the interface needs choosing where a host has several (Cyclone uses
  one): the one the swarm's hosts share. A swarm flown with --peers A,B
  (no multicast on that network) needs the same peers here, as
  <Discovery><Peers><Peer address="A"/>...</Peers></Discovery>, and
  ParticipantIndex auto; a swarm on a Fast DDS Discovery Server cannot be
  joined by Cyclone (that protocol is Fast DDS' own). docs/interop.md.
  Use: CYCLONEDDS_URI=file://$PWD/tests/interop/cyclone_lan.xml
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>spdp</AllowMulticast>
    </General>
  </Domain>
</CycloneDDS>
