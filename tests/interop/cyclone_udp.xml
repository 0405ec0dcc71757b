<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS joining a swarm that runs with --transport udp or local (the
  same wire): every swarm process uses UDP on 127.0.0.1 only and
  discovers by unicast, sending its participant announcements to the ports
  of participant indices 0..119 on 127.0.0.1 (7400 + 250 d + 10 + 2 i).
  So: the loopback interface, no multicast, peer 127.0.0.1, and a
  participant index of our own (auto: the first free one; its port is in
  the swarm's range) whose announcements also go to indices 0..119.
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
      <MaxAutoParticipantIndex>119</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
