#!/usr/bin/env bash
# Makes a TEST certificate authority, one identity per robot, and the signed DDS Security
# governance and permissions documents for an MCDT team (docs/distributed.md, "Secure teams").
#
#   scripts/make_dds_security.sh DIR ROBOT_ID...      e.g.  scripts/make_dds_security.sh sec 1 2 3
#
# Writes DIR/ca_cert.pem (identity and permissions CA), DIR/robot<ID>_{cert,key}.pem,
# DIR/governance.p7s and DIR/permissions.p7s (S/MIME-signed by the CA). Pass DIR as
# --security DIR (mcdt run --robot / mcdt launch) or as the dds bridges' `security` param.
# The CA key stays in DIR: this is for tests and trials, not for a real fleet.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 DIR ROBOT_ID..." >&2
  exit 1
fi
dir=$1
shift
mkdir -p "$dir"
cd "$dir"
days=3650
openssl ecparam -name prime256v1 -genkey -noout -out ca_key.pem
openssl req -x509 -new -key ca_key.pem -days $days -subj "/O=MCDT/CN=MCDT test CA" -out ca_cert.pem 2>/dev/null

grants=""
for id in "$@"; do
  case $id in '' | *[!0-9]*) echo "robot id must be a number: $id" >&2; exit 1 ;; esac
  openssl ecparam -name prime256v1 -genkey -noout -out "robot${id}_key.pem"
  openssl req -new -key "robot${id}_key.pem" -subj "/O=MCDT/CN=robot${id}" -out "robot${id}.csr" 2>/dev/null
  openssl x509 -req -in "robot${id}.csr" -CA ca_cert.pem -CAkey ca_key.pem -CAcreateserial -days $days \
    -out "robot${id}_cert.pem" 2>/dev/null
  rm -f "robot${id}.csr"
  grants+="
    <grant name=\"robot${id}\">
      <subject_name>CN=robot${id},O=MCDT</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2045-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>mcdt_*</topic></topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>mcdt_*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>"
done

# Only authenticated participants join; discovery, liveliness and data are encrypted and
# every topic needs read and write permission.
cat > governance.xml <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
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
XML
cat > permissions.xml <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>${grants}
  </permissions>
</dds>
XML
for doc in governance permissions; do
  openssl smime -sign -in "$doc.xml" -text -out "$doc.p7s" -signer ca_cert.pem -inkey ca_key.pem
done
echo "DDS Security test files for robots $* in $PWD"
