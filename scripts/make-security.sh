#!/bin/bash
# Makes the DDS-Security files of a graph (Fast DDS's built-in PKI-DH authentication,
# Access-Permissions and AES-GCM-GMAC): a certificate authority, one certificate and key per host
# of the graph, the governance (every participant authenticated, discovery, liveliness and data
# submessages encrypted, read and write access controlled) and, per host, permissions derived from the graph
# itself: a host may publish a topic only where the graph puts a publisher of it, and subscribe
# only where it puts a subscriber. Everything is signed by the CA with openssl.
#
#   scripts/make-security.sh GRAPH.yaml OUT_DIR [ENGRAIS_HOST_BINARY]
#
# OUT_DIR is what a graph's `security: {directory: OUT_DIR}` or ENGRAIS_DDS_SECURITY names. It
# holds private keys: make it on the machine that uses it, keep it out of version control (the
# repository ignores nothing of it for you), and copy each board only its own HOST.* files with
# ca.cert.pem and governance.p7s. A second run over the same OUT_DIR keeps the CA and makes the
# rest again (new permissions after a graph change).
set -euo pipefail
if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  echo "usage: $0 GRAPH.yaml OUT_DIR [ENGRAIS_HOST_BINARY]" >&2
  exit 2
fi
graph=$1
out=$2
host_bin=${3:-$(command -v engrais-host || echo "$(dirname "$0")/../build/release/bin/engrais-host")}
command -v openssl >/dev/null || { echo "$0: openssl is not installed" >&2; exit 2; }
[ -x "$host_bin" ] || { echo "$0: no engrais-host at '$host_bin' (third argument)" >&2; exit 2; }

hosts=$("$host_bin" --graph "$graph" --list-hosts) || exit 2
topics=$("$host_bin" --graph "$graph" --list-topics) || exit 2
[ -n "$hosts" ] || { echo "$0: $graph has no hosts: nothing to secure" >&2; exit 2; }
mkdir -p "$out"
umask 077
cd "$out"

if [ ! -f ca.key.pem ] || [ ! -f ca.cert.pem ]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca.key.pem 2>/dev/null
  openssl req -x509 -new -key ca.key.pem -out ca.cert.pem -days 3650 -sha256 \
    -subj "/O=Engrais/CN=Engrais CA" 2>/dev/null
fi

# Valid from a day ago, so that a board whose clock is a little behind accepts them.
not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
not_after=$(date -u -d '+10 years' +%Y-%m-%dT%H:%M:%S)

# Whole RTPS messages are not protected (rtps_protection_kind NONE); every submessage of
# discovery, liveliness and user data still is, with the payloads, so nothing of the graph is
# readable or writable without the CA's certificate. Fast DDS 2.9 may abort a participant that
# protects whole messages when one of its writers sends with no remote participant left
# (SecurityManager::encode_rtps_message asserts a non-empty list of receivers): once in 63 secured
# runs of scripts/match_time.sh, a host whose peer had just ended, and a fast-discovery-server at
# once.
cat >governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>232</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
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
openssl smime -sign -in governance.xml -text -out governance.p7s -signer ca.cert.pem \
  -inkey ca.key.pem 2>/dev/null

# The topics of `host` in `role` (publish or subscribe) as DDS topic names (ROS 2's rt/ prefix).
topics_of() {
  awk -v h="$1" -v r="$2" '$1 == h && $2 == r { print "rt" $3 }' <<<"$topics"
}

for h in $hosts; do
  subject="/O=Engrais/CN=$h"
  openssl ecparam -name prime256v1 -genkey -noout -out "$h.key.pem" 2>/dev/null
  openssl req -new -key "$h.key.pem" -out "$h.csr.pem" -subj "$subject" 2>/dev/null
  openssl x509 -req -in "$h.csr.pem" -CA ca.cert.pem -CAkey ca.key.pem -CAcreateserial \
    -out "$h.cert.pem" -days 3650 -sha256 2>/dev/null
  rm -f "$h.csr.pem"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">'
    echo '  <permissions>'
    echo "    <grant name=\"$h\">"
    echo "      <subject_name>CN=$h,O=Engrais</subject_name>"
    echo "      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>"
    echo '      <allow_rule>'
    echo '        <domains><id_range><min>0</min><max>232</max></id_range></domains>'
    for role in publish subscribe; do
      list=$(topics_of "$h" "$role")
      [ -n "$list" ] || continue
      echo "        <$role><topics>"
      for t in $list; do echo "          <topic>$t</topic>"; done
      echo "        </topics></$role>"
    done
    echo '      </allow_rule>'
    echo '      <default>DENY</default>'
    echo '    </grant>'
    echo '  </permissions>'
    echo '</dds>'
  } >"$h.permissions.xml"
  openssl smime -sign -in "$h.permissions.xml" -text -out "$h.permissions.p7s" \
    -signer ca.cert.pem -inkey ca.key.pem 2>/dev/null
done
echo "make-security: CA, governance and $(wc -w <<<"$hosts") hosts ($(echo $hosts)) in $PWD"
