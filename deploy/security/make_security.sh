#!/usr/bin/env bash
# Makes the DDS Security files of a GraphProx deployment with openssl:
#
#   OUT_DIR/ca.pem, ca.key            the CA: identity CA and permissions CA at once
#   OUT_DIR/identities/NAME/cert.pem  NAME's identity certificate (CN=NAME, O=GraphProx)
#   OUT_DIR/identities/NAME/key.pem   NAME's private key (mode 600)
#   OUT_DIR/governance.xml, .p7s      the domain rules, and signed by the CA
#   OUT_DIR/permissions.xml, .p7s     one grant per identity in OUT_DIR, and signed
#
# Idempotent: an existing CA and existing identities are kept (--new-ca makes
# a new CA and re-issues every identity); governance and permissions are
# rewritten on every run and grant every identity under OUT_DIR/identities.
set -euo pipefail

# usage [STATUS]: to stdout for --help (status 0), else to stderr (status 2).
usage() {
  local status=${1:-2}
  ((status == 0)) || exec >&2
  cat <<'EOF'
usage: make_security.sh [--new-ca] [--run-id ID] [--days N] OUT_DIR NAME [NAME...]
  OUT_DIR       folder for the CA, identities, governance and permissions (made if missing)
  NAME          an identity to issue (one per host or process): 1-64 of A-Z a-z 0-9 . _ -
  --new-ca      replace an existing CA and re-issue every identity in OUT_DIR
  --run-id ID   grant access to run ID's partitions only (graphprox.ID, graphprox.ID.*); default every run
  --days N      validity of new certificates and of the grants (default 3650)
EOF
  exit "$status"
}

die() {
  echo "make_security: $*" >&2
  exit 1
}

new_ca=0
run_id=""
days=3650
while (($#)); do
  case "$1" in
    --new-ca) new_ca=1; shift ;;
    --run-id) (($# >= 2)) || usage; run_id="$2"; shift 2 ;;
    --days) (($# >= 2)) || usage; days="$2"; shift 2 ;;
    -h | --help) usage 0 ;;
    --) shift; break ;;
    -*) echo "make_security: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
(($# >= 2)) || usage
out="$1"
shift
names=("$@")

command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
[[ "$days" =~ ^[1-9][0-9]{0,4}$ ]] || die "--days must be a number of days, got '$days'"
if [[ -n "$run_id" && ! "$run_id" =~ ^[A-Za-z0-9_-]{1,64}$ ]]; then
  die "--run-id: use 1 to 64 of A-Z a-z 0-9 _ -, got '$run_id'"
fi
for n in "${names[@]}"; do
  [[ "$n" =~ ^[A-Za-z0-9._-]{1,64}$ && "$n" != .* ]] ||
    die "identity name '$n': use 1 to 64 of A-Z a-z 0-9 . _ - (not starting with .)"
done

mkdir -p "$out/identities" || die "cannot create $out"
out="$(cd "$out" && pwd)"
umask 077
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# An EC P-256 key (Cyclone's auth plugin takes RSA-2048 or P-256; P-256 is faster).
new_key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>"$tmp/err" ||
  die "openssl genpkey failed: $(cat "$tmp/err")"; chmod 600 "$1"; }

if ((new_ca)) || [[ ! -s "$out/ca.pem" || ! -s "$out/ca.key" ]]; then
  echo "make_security: new CA in $out/ca.pem"
  new_key "$out/ca.key"
  openssl req -x509 -new -key "$out/ca.key" -sha256 -days "$days" -subj "/O=GraphProx/CN=GraphProx CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    -out "$out/ca.pem" 2>"$tmp/err" || die "openssl req (CA) failed: $(cat "$tmp/err")"
  chmod 644 "$out/ca.pem"
  # Certificates of the old CA are worthless now: re-issue every identity.
  for d in "$out"/identities/*/; do
    [[ -d "$d" ]] && names+=("$(basename "$d")") && rm -f "$d/cert.pem"
  done
else
  echo "make_security: keeping the CA in $out/ca.pem (--new-ca replaces it)"
fi

issue() {
  local name="$1" dir="$out/identities/$1"
  mkdir -p "$dir"
  if [[ -s "$dir/cert.pem" && -s "$dir/key.pem" ]] &&
    openssl verify -CAfile "$out/ca.pem" "$dir/cert.pem" >/dev/null 2>&1; then
    echo "make_security: keeping identity $name"
    return
  fi
  echo "make_security: issuing identity $name"
  new_key "$dir/key.pem"
  openssl req -new -key "$dir/key.pem" -subj "/O=GraphProx/CN=$name" -out "$tmp/$name.csr" \
    2>"$tmp/err" || die "openssl req ($name) failed: $(cat "$tmp/err")"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$tmp/ext"
  openssl x509 -req -in "$tmp/$name.csr" -CA "$out/ca.pem" -CAkey "$out/ca.key" -CAcreateserial \
    -CAserial "$tmp/serial" -sha256 -days "$days" -extfile "$tmp/ext" -out "$dir/cert.pem" \
    2>"$tmp/err" || die "openssl x509 ($name) failed: $(cat "$tmp/err")"
  chmod 644 "$dir/cert.pem"
}

declare -A seen=()
for n in "${names[@]}"; do
  [[ -n "${seen[$n]:-}" ]] && continue
  seen[$n]=1
  issue "$n"
done

# Every secured participant must authenticate and be allowed to join; discovery,
# liveliness and all RTPS messages are encrypted, and so is every payload.
cat >"$out/governance.xml" <<'EOF'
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
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

# With a run id: its own partition and the per-run-folder ones that
# `graphprox train` gives it (graphprox.ID.<hash>).
if [[ -n "${run_id:-}" ]]; then
  part_list="<partition>graphprox.$run_id</partition><partition>graphprox.$run_id.*</partition>"
else
  part_list="<partition>graphprox.*</partition>"
fi
not_before="$(date -u -d "-1 day" +%Y-%m-%dT%H:%M:%S)"  # a day back for clock skew
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
topics="<topics><topic>trajectory</topic><topic>weights</topic><topic>status</topic><topic>heartbeat</topic><topic>control</topic></topics>"
parts="<partitions>$part_list</partitions>"
{
  cat <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
  for d in "$out"/identities/*/; do
    n="$(basename "$d")"
    [[ -s "$d/cert.pem" ]] || continue
    cat <<EOF
    <grant name="graphprox_$n">
      <subject_name>CN=$n,O=GraphProx</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>$topics$parts</publish>
        <subscribe>$topics$parts</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
  done
  cat <<'EOF'
  </permissions>
</dds>
EOF
} >"$out/permissions.xml"

for doc in governance permissions; do
  openssl smime -sign -in "$out/$doc.xml" -text -out "$tmp/$doc.p7s" -signer "$out/ca.pem" \
    -inkey "$out/ca.key" 2>"$tmp/err" || die "openssl smime ($doc) failed: $(cat "$tmp/err")"
  mv "$tmp/$doc.p7s" "$out/$doc.p7s"
  chmod 644 "$out/$doc.xml" "$out/$doc.p7s"
done
chmod 600 "$out/ca.key"
echo "make_security: done: $out (identities: $(ls "$out/identities" | tr '\n' ' '))"
