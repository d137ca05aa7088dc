#!/usr/bin/env bash
# DDS Security for a pdsim deployment (Cyclone DDS's authentication, access control and
# cryptography plugins): the keys, the signed governance and permissions, and each host's
# Cyclone configuration with security on.
#
#   deploy/dds/security.sh init DIR [--base CONFIG] [--days N]
#       DIR/identity_ca.{pem,key}     the identity CA: signs each host's identity
#       DIR/permissions_ca.{pem,key}  a separate permissions CA: signs governance and permissions
#                                     (with one CA for both, a participant of Cyclone 0.10 could
#                                     sign its own permissions: never one CA)
#       DIR/governance.{xml,p7s}      unauthenticated participants refused, join access control,
#                                     discovery and liveliness protected, data encrypted, on
#                                     every pdsim topic (pdsim_*)
#   deploy/dds/security.sh add-host DIR NAME [--role service|monitor]
#       DIR/hosts/NAME/identity.{pem,key}   NAME's identity (CN=NAME), signed by the identity CA
#       DIR/hosts/NAME/permissions.{xml,p7s} service: publish and subscribe every pdsim topic;
#                                     monitor: subscribe only
#       DIR/hosts/NAME/dds.xml        CONFIG (default deploy/dds/loopback.xml) with NAME's
#                                     security; give it to pdsim (--dds-config) on NAME
#
# The CA keys stay with whoever adds hosts; a host needs its own directory, the two CA
# certificates and the governance (docs/cosim.md, DDS Security). Keys: EC prime256v1.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
plugins=/usr/lib/x86_64-linux-gnu/libddsc0debian
die() { echo "security.sh: $*" >&2; exit 2; }
usage() { sed -n '2,25p' "$0" >&2; exit 2; }

# sign FILE: FILE.p7s, FILE signed by the permissions CA (S/MIME, clear text, as DDS Security has it).
sign() {
  openssl smime -sign -text -in "$1" -out "${1%.xml}.p7s" -signer "$dir/permissions_ca.pem" \
    -inkey "$dir/permissions_ca.key" 2>/dev/null || die "could not sign $1"
}

new_ca() {  # new_ca NAME SUBJECT
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days "$days" \
    -subj "$2" -keyout "$dir/$1.key" -out "$dir/$1.pem" 2>/dev/null || die "openssl could not make $1"
  chmod 600 "$dir/$1.key"
}

governance() {
  cat <<XML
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
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>pdsim_*</topic_expression>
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
}

permissions() {  # permissions NAME ROLE
  local publish=""
  [ "$2" = service ] && publish="<publish><topics><topic>pdsim_*</topic></topics><partitions><partition>*</partition></partitions></publish>"
  cat <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$1_$2">
      <subject_name>CN=$1</subject_name>
      <validity><not_before>$(date -u +%Y-%m-%dT%H:%M:%S)</not_before><not_after>$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        $publish
        <subscribe><topics><topic>pdsim_*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
}

security_block() {  # security_block HOSTDIR
  cat <<XML
    <Security>
      <Authentication>
        <Library path="$plugins/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:$dir/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:$1/identity.pem</IdentityCertificate>
        <PrivateKey>file:$1/identity.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="$plugins/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:$dir/permissions_ca.pem</PermissionsCA>
        <Governance>file:$dir/governance.p7s</Governance>
        <Permissions>file:$1/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="$plugins/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
XML
}

[ $# -ge 2 ] || usage
command=$1 dir=$2; shift 2
days=3650 base="$here/loopback.xml" role=service name=""
[ "$command" = add-host ] && { [ $# -ge 1 ] || usage; name=$1; shift; }
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base=$2; shift 2 ;;
    --days) days=$2; shift 2 ;;
    --role) role=$2; shift 2 ;;
    *) die "unknown argument \`$1\` (see the header of $0)" ;;
  esac
done
[[ "$days" =~ ^[1-9][0-9]*$ ]] || die "--days $days: give a whole number of days > 0, e.g. --days 365"
command -v openssl > /dev/null || die "openssl is not installed (apt-get install openssl)"
[ -d "$plugins" ] || die "Cyclone's security plugins are not in $plugins (apt-get install libddsc0debian)"
case "$command" in
  init)
    [ ! -e "$dir/identity_ca.pem" ] || die "$dir already holds a deployment's keys; give another DIR, or add hosts to it with add-host"
    mkdir -p "$dir" && dir=$(cd "$dir" && pwd)
    new_ca identity_ca "/CN=pdsim identity CA"
    new_ca permissions_ca "/CN=pdsim permissions CA"
    governance > "$dir/governance.xml"
    sign "$dir/governance.xml"
    echo "keys for a deployment in $dir; add each host with: $0 add-host $dir NAME"
    ;;
  add-host)
    [ -f "$dir/identity_ca.key" ] || die "$dir has no identity CA: make the deployment first ($0 init $dir)"
    dir=$(cd "$dir" && pwd)
    [[ "$name" =~ ^[A-Za-z0-9][A-Za-z0-9.-]*$ ]] || die "host name \`$name\`: use letters, digits, dots and dashes, e.g. gpu-box-1"
    [ "$role" = service ] || [ "$role" = monitor ] || die "--role $role: use service (publishes and subscribes) or monitor (subscribes only)"
    [ -f "$base" ] || die "--base $base: no such configuration file"
    grep -q "</Domain>" "$base" || die "--base $base: no <Domain> element to add the security to"
    host="$dir/hosts/$name"
    [ ! -e "$host" ] || die "$host exists: host $name was added before"
    mkdir -p "$host"
    openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/CN=$name" \
      -keyout "$host/identity.key" -out "$host/identity.csr" 2>/dev/null || die "openssl could not make $name's key"
    chmod 600 "$host/identity.key"
    openssl x509 -req -in "$host/identity.csr" -CA "$dir/identity_ca.pem" -CAkey "$dir/identity_ca.key" \
      -CAcreateserial -days "$days" -out "$host/identity.pem" 2>/dev/null || die "openssl could not sign $name's identity"
    rm -f "$host/identity.csr"
    permissions "$name" "$role" > "$host/permissions.xml"
    sign "$host/permissions.xml"
    block=$(security_block "$host")
    awk -v block="$block" '/<\/Domain>/ && !done { print block; done = 1 } { print }' "$base" > "$host/dds.xml"
    echo "host $name ($role): pdsim ... --dds-config $host/dds.xml"
    ;;
  *) usage ;;
esac
