<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Situate's default Cyclone DDS configuration: loopback only, on every domain id.
  Every Situate program that opens DDS uses this file unless CYCLONEDDS_URI is already set
  (robot/dds/core/loopback.hpp). No packet leaves the machine:
    - the only network interface is lo;
    - multicast is off, so discovery is unicast to the one peer 127.0.0.1, probing the
      ports of participant indices 0..MaxAutoParticipantIndex;
    - ParticipantIndex auto is required once multicast is off (each participant takes a free
      index and so a known port);
    - shared memory (iceoryx) is off.
  For a robot on a LAN see cyclonedds-lan.xml beside this file.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Room for the server, the simulator, tools (ddsperf) and parallel tests on one domain. -->
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
