<?xml version="1.0" encoding="UTF-8" ?>
<!--
  A documented variant for a real robot on a LAN; NOT the default, and never used by the
  tests. Use it only on a network you control, by setting it explicitly:

      CYCLONEDDS_URI=file:///path/to/deploy/cyclonedds-lan.xml situate-server (robot dds)

  Edit before use:
    - NetworkInterface: the card that faces the robot (here eth0), never "autodetermine".
    - Peers: the robot's address (here 192.168.10.20) and this host's; discovery stays unicast
      to exactly these hosts, so nothing is multicast to the rest of the network.
    - Keep the robot and the server on one DDS domain id, and give each robot its own
      partition (situate-sim with its partition flag, DdsRobotOptions::partition).
  Multicast could be enabled (AllowMulticast spdp) on an isolated robot network only.
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="eth0" />
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="192.168.10.20" />
        <Peer address="192.168.10.10" />
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
  </Domain>
</CycloneDDS>
