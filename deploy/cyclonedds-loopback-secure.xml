<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Loopback with DDS Security: deploy/cyclonedds-loopback.xml (interface lo, multicast off,
  unicast discovery to 127.0.0.1, participant index auto, no shared memory) plus
  authentication, access control and encryption with Cyclone's builtin plugins. For the tests
  (tests/dds/secure_link_test.cpp, tests/api/dds_run_test.py secure) and for trying the secure
  link on one machine; development stays on the plain loopback file.

  SITUATE_DDS_SECURITY names the directory of this participant's identity, as
  deploy/security/make-test-pki.sh makes it (identity_ca.pem, identity.pem, identity.key,
  permissions_ca.pem, governance.p7s, permissions.p7s); each process has its own:

      deploy/security/make-test-pki.sh /tmp/pki
      SITUATE_DDS_SECURITY=/tmp/pki/robot CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-loopback-secure.xml \
        build/bin/situate-sim --world robot/sim/worlds/paper.json
      SITUATE_DDS_SECURITY=/tmp/pki/server CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds-loopback-secure.xml \
        build/bin/situate-server --robot dds

  Unset, the participant is refused with a message saying so; a missing file is named.
  The plugins are found under their names (Debian's libddsc looks in its libddsc0debian/).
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
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1" />
      </Peers>
    </Discovery>
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication" />
        <IdentityCA>file:${SITUATE_DDS_SECURITY:?set SITUATE_DDS_SECURITY to this participant's identity directory}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${SITUATE_DDS_SECURITY:?}/identity.pem</IdentityCertificate>
        <PrivateKey>file:${SITUATE_DDS_SECURITY:?}/identity.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control" />
        <PermissionsCA>file:${SITUATE_DDS_SECURITY:?}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${SITUATE_DDS_SECURITY:?}/governance.p7s</Governance>
        <Permissions>file:${SITUATE_DDS_SECURITY:?}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto" />
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
