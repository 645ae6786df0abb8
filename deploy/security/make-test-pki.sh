#!/bin/bash
# Makes a test PKI for DDS Security on Situate's robot link (issue 17, item 1) with openssl:
# an identity CA and a permissions CA, an identity (key and certificate) for the server and for
# the robot, the domain governance, and each identity's permissions, the last two signed by the
# permissions CA as S/MIME (what DDS Security's builtin access control plugin reads).
#
# usage: make-test-pki.sh [--with-intruders] [--days N] OUT_DIR
#
# OUT_DIR/<identity>/ holds everything one participant needs, under the names
# deploy/cyclonedds-lan.xml and deploy/cyclonedds-loopback-secure.xml expect:
#     identity_ca.pem     the identity CA's certificate (whom to trust as peers)
#     identity.pem        this participant's certificate, signed by the identity CA
#     identity.key        its private key (mode 0600)
#     permissions_ca.pem  the permissions CA's certificate
#     governance.p7s      the domain governance, signed
#     permissions.p7s     this participant's permissions, signed
# Identities: server (writes the commands, the safety topic and the simulator's controls; reads
# the rest) and robot (writes the results, acks, speech in, status, heartbeat and the
# simulator's truth; reads the commands). The CAs' private keys stay in OUT_DIR/ca/; a machine
# gets only its own identity's directory.
#
# --with-intruders adds, for tests only, identities that must be refused:
#     intruder  a certificate from the same identity CA and validly signed permissions that
#               grant it nothing of Situate's (only topics intruder/*);
#     forger    a certificate from the same identity CA, and permissions that grant it every
#               topic but are signed by a permissions CA of its own (its permissions_ca.pem is
#               that rogue CA, which signs its governance too), so its own participant
#               starts and only the peers can refuse it.
# Never give an intruder identity to a deployment.
#
# The files are for tests and for trying the link out: keys are unencrypted EC P-256 keys, and
# the certificates and permissions are valid for --days days (default 365; the permissions
# from yesterday, against clocks a little behind).
# Exit codes: 0 done, 2 bad usage, 1 openssl failed (its message on stderr).
set -euo pipefail

usage() {
  echo "usage: $0 [--with-intruders] [--days N] OUT_DIR" >&2
  exit 2
}

intruders=0
days=365
out=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --with-intruders) intruders=1 ;;
    --days)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]{0,4}$ ]] || { echo "$0: --days needs a number of days (1..99999)" >&2; exit 2; }
      days="$2"
      shift
      ;;
    -h | --help) usage ;;
    -*) echo "$0: unknown option $1" >&2; usage ;;
    *)
      [[ -z "$out" ]] || usage
      out="$1"
      ;;
  esac
  shift
done
[[ -n "$out" ]] || usage
command -v openssl >/dev/null || { echo "$0: openssl not found (apt-get install openssl)" >&2; exit 1; }

# Every Situate program accepts DDS domains 0..230 (schemas/limits.hpp, kDdsDomain).
readonly DOMAIN_MIN=0 DOMAIN_MAX=230
readonly ORG="Situate test PKI"

# Topics each role writes (publishes) and reads (subscribes): robot/dds/core/wire.hpp.
readonly COMMANDS="situate/navigation/goal situate/perception/request situate/manipulation/command
  situate/skill/command situate/face situate/speech/out situate/safety situate/sim/control"
readonly REPORTS="situate/navigation/result situate/perception/result situate/manipulation/result
  situate/skill/result situate/ack situate/speech/in situate/status situate/heartbeat situate/sim/truth"

mkdir -p "$out/ca"
out="$(cd "$out" && pwd)"
umask 077
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

ossl() {
  if ! openssl "$@" 2>"$work/err"; then
    echo "$0: openssl $1 failed:" >&2
    cat "$work/err" >&2
    exit 1
  fi
}

# Dates for the permissions' validity, in the form DDS Security wants (CCYY-MM-DDThh:mm:ss).
not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"

# new_ca NAME CN: a self-signed CA in $out/ca/NAME.{key,pem}.
new_ca() {
  ossl ecparam -name prime256v1 -genkey -noout -out "$out/ca/$1.key"
  ossl req -x509 -new -key "$out/ca/$1.key" -out "$out/ca/$1.pem" -days "$((days + 1))" -sha256 \
    -subj "/O=$ORG/CN=$2" -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign"
}

# sign_smime CA XML OUT: XML signed by CA as S/MIME (clear text, readable by people).
sign_smime() {
  ossl smime -sign -text -in "$2" -out "$3" -signer "$out/ca/$1.pem" -inkey "$out/ca/$1.key"
}

# topics_xml TOPIC...: the <topics> element over these names.
topics_xml() {
  echo "          <topics>"
  for t in "$@"; do echo "            <topic>$t</topic>"; done
  echo "          </topics>"
}

# permissions_xml CN PUBLISH SUBSCRIBE: a grant for the subject CN=..,O=.. that may publish and
# subscribe the topics named (space-separated) in these partitions: any (each robot is a
# partition of its own); everything else is denied.
permissions_xml() {
  local cn="$1" pub sub
  # (read splits the lists into words, newlines included, and never expands "situate/*")
  read -r -d "" -a pub <<<"$2" || true
  read -r -d "" -a sub <<<"$3" || true
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Situate's DDS Security permissions for $cn (made by deploy/security/make-test-pki.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$cn">
      <subject_name>CN=$cn,O=$ORG</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range>
        </domains>
        <publish>
$(topics_xml "${pub[@]}")
          <partitions><partition>*</partition></partitions>
        </publish>
        <subscribe>
$(topics_xml "${sub[@]}")
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# The governance: only authenticated participants join; join, read and write access are
# checked on every topic; discovery, liveliness, the RTPS messages and every topic's metadata
# and data are encrypted (AES-GCM).
cat >"$work/governance.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- Situate's DDS Security governance (made by deploy/security/make-test-pki.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>$DOMAIN_MIN</min><max>$DOMAIN_MAX</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

new_ca identity_ca "Situate identity CA"
new_ca permissions_ca "Situate permissions CA"
cp "$work/governance.xml" "$out/ca/governance.xml"
sign_smime permissions_ca "$work/governance.xml" "$out/ca/governance.p7s"

# identity NAME PUBLISH SUBSCRIBE [PERMISSIONS_CA]: $out/NAME/ with a certificate for
# CN=situate-NAME from the identity CA, and permissions signed by PERMISSIONS_CA (default
# permissions_ca).
identity() {
  local name="situate-$1" pub="$2" sub="$3" pca="${4:-permissions_ca}" dir="$out/$1"
  made+=("$1")
  mkdir -p "$dir"
  ossl ecparam -name prime256v1 -genkey -noout -out "$dir/identity.key"
  ossl req -new -key "$dir/identity.key" -out "$work/$name.csr" -subj "/O=$ORG/CN=$name"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$work/$name.ext"
  ossl x509 -req -in "$work/$name.csr" -CA "$out/ca/identity_ca.pem" -CAkey "$out/ca/identity_ca.key" \
    -CAcreateserial -CAserial "$work/identity_ca.srl" -days "$days" -sha256 -extfile "$work/$name.ext" \
    -out "$dir/identity.pem"
  permissions_xml "$name" "$pub" "$sub" >"$dir/permissions.xml"
  sign_smime "$pca" "$dir/permissions.xml" "$dir/permissions.p7s"
  cp "$out/ca/identity_ca.pem" "$dir/identity_ca.pem"
  cp "$out/ca/$pca.pem" "$dir/permissions_ca.pem"
  if [[ $pca == permissions_ca ]]; then
    cp "$out/ca/governance.p7s" "$dir/governance.p7s"
  else # the same governance, signed by the CA this participant trusts (or its own check fails)
    sign_smime "$pca" "$out/ca/governance.xml" "$dir/governance.p7s"
  fi
  chmod 0644 "$dir"/*.pem "$dir"/*.p7s "$dir"/*.xml
  chmod 0755 "$dir"
}

made=()
identity server "$COMMANDS" "$REPORTS"
identity robot "$REPORTS" "$COMMANDS"
if [[ $intruders == 1 ]]; then
  identity intruder "intruder/*" "intruder/*"
  # The forger's own permissions CA, which no honest participant trusts.
  new_ca forger_ca "Forged permissions CA"
  identity forger "situate/* intruder/*" "situate/* intruder/*" forger_ca
fi
chmod 0755 "$out" "$out/ca"
chmod 0644 "$out"/ca/*.pem "$out"/ca/*.p7s "$out"/ca/*.xml
echo "$0: made ${made[*]} in $out"
