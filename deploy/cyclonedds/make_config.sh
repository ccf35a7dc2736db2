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

# usage [STATUS]: the header above; to stdout for --help (status 0), else to stderr.
usage() {
  local status=${1:-2}
  ((status == 0)) || exec >&2
  sed -n '2,9s/^# \{0,1\}//p' "${BASH_SOURCE[0]}"
  exit "$status"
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

# Fills the placeholders outside XML comments only: the template's own
# comment names them and must keep doing so. (The values are checked above:
# no '&' or '\' that awk's gsub would read specially.)
render() {
  awk -v interface="$interface" -v multicast="$multicast" -v peers="$peer_xml" '
    function fill(s) {
      gsub(/@INTERFACE@/, interface, s)
      gsub(/@MULTICAST@/, multicast, s)
      gsub(/@PEERS@/, peers, s)
      return s
    }
    {
      line = $0; out = ""
      while (line != "") {
        if (in_comment) {
          i = index(line, "-->")
          if (i == 0) { out = out line; line = "" }
          else { out = out substr(line, 1, i + 2); line = substr(line, i + 3); in_comment = 0 }
        } else {
          i = index(line, "<!--")
          if (i == 0) { out = out fill(line); line = "" }
          else { out = out fill(substr(line, 1, i - 1)) "<!--"; line = substr(line, i + 4); in_comment = 1 }
        }
      }
      print out
    }' "$template"
}

if [[ -z "$out" ]]; then
  render
else
  tmp=$(mktemp "$out.XXXXXX")
  render > "$tmp"
  chmod 644 "$tmp"
  mv -f "$tmp" "$out"
fi
