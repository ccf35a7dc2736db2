#!/usr/bin/env bash
# Makes one host's Cyclone DDS config from multihost.xml.in (see README.md):
#
#   deploy/cyclonedds/make_config.sh --interface eth0 --peers 10.0.0.1,10.0.0.2 [--multicast] [--out FILE]
#
# --peers lists every host of the run (this one included), by address or
# name, comma- or space-separated. Without --multicast discovery is unicast to
# those peers only. Writes to stdout without --out; with --out the file is
# replaced atomically.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
template="$here/multihost.xml.in"
interface="" peers="" multicast=false out=""

usage() {
  sed -n '2,9s/^# \{0,1\}//p' "${BASH_SOURCE[0]}" >&2
  exit "${1:-2}"
}

while [[ $# -gt 0 ]]; do
  case "$1" in
    --interface) interface=${2:?--interface needs a value}; shift 2 ;;
    --peers) peers=${2:?--peers needs a value}; shift 2 ;;
    --multicast) multicast=true; shift ;;
    --template) template=${2:?--template needs a value}; shift 2 ;;
    --out) out=${2:?--out needs a value}; shift 2 ;;
    -h | --help) usage 0 ;;
    *) echo "make_config.sh: unknown argument '$1'" >&2; usage ;;
  esac
done
[[ -n "$interface" ]] || { echo "make_config.sh: --interface is required" >&2; exit 2; }
[[ -n "$peers" ]] || { echo "make_config.sh: --peers is required" >&2; exit 2; }
# An interface name or address goes into XML and sed: allow only plain characters.
if [[ ! "$interface" =~ ^[A-Za-z0-9_.:@-]+$ ]]; then
  echo "make_config.sh: bad interface name '$interface'" >&2
  exit 2
fi

peer_xml=""
for p in ${peers//,/ }; do
  if [[ ! "$p" =~ ^[A-Za-z0-9_.:-]+$ ]]; then
    echo "make_config.sh: bad peer '$p'" >&2
    exit 2
  fi
  peer_xml+="<Peer address=\"$p\"/>"
done

render() {
  sed -e "s|@INTERFACE@|$interface|" -e "s|@MULTICAST@|$multicast|" \
    -e "s|@PEERS@|$peer_xml|" "$template"
}

if [[ -z "$out" ]]; then
  render
else
  tmp=$(mktemp "$out.XXXXXX")
  render > "$tmp"
  chmod 644 "$tmp"
  mv -f "$tmp" "$out"
fi
