<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS joining a swarm that runs with --transport udp or local (the
  same wire): every swarm process uses UDP on 127.0.0.1 only and
  discovers by unicast (docs/deployment.md, "Discovery: the swarm's star"):
  sim_world has participant index 119, the ground stations 115..118, and the
  agents 0..114 announce to those hubs only (ports 7400 + 250 d + 10 + 2 i).
  So: the loopback interface, no multicast, peer 127.0.0.1, and a
  participant index of our own (auto: the first free one) whose
  announcements go to the indices below MaxAutoParticipantIndex: 120 takes
  in sim_world's 119 (with 119, Cyclone never announces to sim_world).
  Use: CYCLONEDDS_URI=file://$PWD/tests/interop/cyclone_udp.xml (docs/interop.md).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
