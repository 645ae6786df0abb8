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

  Secure by default (DDS Security: authentication, access control, encryption; see
  deploy/CONFIGURATION.md, "DDS Security on a LAN"). Each host installs its own identity
  directory, as deploy/security/make-test-pki.sh makes one (or your own CA does), at
  /etc/situate/dds-security/:
      identity_ca.pem  identity.pem  identity.key  permissions_ca.pem  governance.p7s  permissions.p7s
  SITUATE_DDS_SECURITY overrides that directory; SITUATE_DDS_PRIVATE_KEY overrides the key's
  path alone (the systemd units pass the key as a credential, deploy/systemd/dds-security.conf).
  A participant whose files are missing is refused, and Cyclone's message names the file:
  nothing on this link runs unauthenticated. To run a LAN without security (not advised), delete
  the Security element.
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
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication" />
        <IdentityCA>file:${SITUATE_DDS_SECURITY:-/etc/situate/dds-security}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${SITUATE_DDS_SECURITY:-/etc/situate/dds-security}/identity.pem</IdentityCertificate>
        <PrivateKey>file:${SITUATE_DDS_PRIVATE_KEY:-${SITUATE_DDS_SECURITY:-/etc/situate/dds-security}/identity.key}</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control" />
        <PermissionsCA>file:${SITUATE_DDS_SECURITY:-/etc/situate/dds-security}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${SITUATE_DDS_SECURITY:-/etc/situate/dds-security}/governance.p7s</Governance>
        <Permissions>file:${SITUATE_DDS_SECURITY:-/etc/situate/dds-security}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto" />
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
