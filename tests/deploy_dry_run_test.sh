#!/usr/bin/env bash
# The multi-host deploy scripts without any host: make_config.sh renders the
# template, launch_hosts.sh --dry-run prints the right ssh/scp commands (and
# runs nothing), graphprox.sbatch with GRAPHPROX_DRY_RUN=1 under a stand-in
# scontrol prints the right srun steps, bad input exits 2, and --help prints
# to stdout and exits 0.
#
#   tests/deploy_dry_run_test.sh SOURCE_DIR
set -euo pipefail

src=${1:?usage: $0 SOURCE_DIR}
work=$(mktemp -d "${TMPDIR:-/tmp}/gp-deploy-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
check() { # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}
has() { grep -qF -- "$2" <<< "$1"; }
count() { grep -cF -- "$2" <<< "$1" || true; }

# ------------------------------------------------------------------ make_config.sh
xml=$("$src/deploy/cyclonedds/make_config.sh" --interface ens5 --peers "10.0.0.1, node2")
check "make_config: interface" has "$xml" '<NetworkInterface name="ens5"/>'
check "make_config: multicast off by default" has "$xml" '<AllowMulticast>false</AllowMulticast>'
check "make_config: peers" has "$xml" '<Peer address="10.0.0.1"/><Peer address="node2"/>'
outside_comments() { perl -0777 -pe 's/<!--.*?-->//gs' <<< "$1"; }
check "make_config: no placeholder left outside comments" test "$(count "$(outside_comments "$xml")" '@')" -eq 0
# The template's own comment names the placeholders; it must come out as written.
template_comment=$(sed -n '1,/-->/p' "$src/deploy/cyclonedds/multihost.xml.in")
check "make_config: the comment keeps its placeholders" test "$(sed -n '1,/-->/p' <<< "$xml")" = "$template_comment"
check "make_config: the comment names @INTERFACE@" has "$template_comment" "@INTERFACE@"
xml=$("$src/deploy/cyclonedds/make_config.sh" --interface eth0 --peers a --multicast)
check "make_config: --multicast" has "$xml" '<AllowMulticast>true</AllowMulticast>'
if command -v python3 > /dev/null; then
  check "make_config: well-formed XML" python3 -c 'import sys, xml.dom.minidom; xml.dom.minidom.parseString(sys.stdin.read())' <<< "$xml"
fi
"$src/deploy/cyclonedds/make_config.sh" --interface eth0 --peers a --out "$work/c.xml"
check "make_config: --out" grep -q '<Peer address="a"/>' "$work/c.xml"
status=0
"$src/deploy/cyclonedds/make_config.sh" --interface 'eth0"/>' --peers a > /dev/null 2>&1 || status=$?
check "make_config: refuses a bad interface name (2)" test "$status" -eq 2

# ------------------------------------------------------------------ --help of the scripts
# --help: the usage on stdout, nothing on stderr, exit 0; a usage error: the
# usage on stderr, nothing on stdout, exit 2.
help_ok() { # help_ok SCRIPT WORD
  local out err status=0
  out=$(bash "$1" --help 2> "$work/help.err") || status=$?
  err=$(cat "$work/help.err")
  [[ $status -eq 0 && -z "$err" ]] && has "$out" "$2"
}
usage_error() { # usage_error SCRIPT ARGS...
  local out status=0
  out=$(bash "$@" 2> "$work/usage.err") || status=$?
  [[ $status -eq 2 && -z "$out" && -s "$work/usage.err" ]]
}
for script in deploy/cyclonedds/make_config.sh deploy/security/make_security.sh deploy/launch_hosts.sh; do
  name=$(basename "$script")
  check "$name --help: stdout, exit 0" help_ok "$src/$script" "$name"
  check "$name --bogus: stderr, exit 2" usage_error "$src/$script" --bogus
done
check "make_security.sh without names: exit 2" usage_error "$src/deploy/security/make_security.sh" "$work/sec"
check "make_security.sh made nothing on a usage error" test ! -e "$work/sec"

# ------------------------------------------------------------------ launch_hosts.sh
cd "$work"
cp "$src/configs/quickstart.textproto" run.textproto
out=$("$src/deploy/launch_hosts.sh" start --learner alice@n1=10.0.0.1 --actors n2,n3 \
  --actors-per-host 2 --config run.textproto --interface eth0 --interface-of n3=ens5 \
  --domain 7 --bin-dir /opt/gp/bin --learner-args "--max-wall 60" --dry-run 2>&1)
check "launch: nothing made by a dry run" test ! -e runs
check "launch: learner's Cyclone file" has "$out" "make_config.sh --interface eth0 --peers 10.0.0.1,n2,n3 --out runs/hosts/quickstart/cyclonedds-10.0.0.1.xml"
check "launch: per-host interface" has "$out" "make_config.sh --interface ens5 --peers 10.0.0.1,n2,n3 --out runs/hosts/quickstart/cyclonedds-n3.xml"
check "launch: files copied to each host" test "$(count "$out" "scp -q -o BatchMode=yes run.textproto ")" -eq 3
check "launch: ssh as the given user" has "$out" "+ ssh -o BatchMode=yes alice@n1 "
check "launch: one learner, on n1" test "$(count "$out" "graphprox-learner --config run.textproto --run-dir run")" -eq 1
check "launch: learner flags passed on" has "$out" "--run-dir run  --max-wall 60 > learner.log"
check "launch: learner uses its Cyclone file and the domain" has "$out" \
  "alice@n1 'cd graphprox/quickstart && CYCLONEDDS_URI=\"file://\$PWD/cyclonedds-10.0.0.1.xml\" GRAPHPROX_DDS_DOMAIN=7 nohup /opt/gp/bin/graphprox-learner"
for id in 1 2; do
  check "launch: actor $id on n2" has "$out" "n2 'cd graphprox/quickstart && CYCLONEDDS_URI=\"file://\$PWD/cyclonedds-n2.xml\" GRAPHPROX_DDS_DOMAIN=7 nohup /opt/gp/bin/graphprox-actor --config run.textproto --actor-id $id > actor-$id.log"
done
for id in 3 4; do
  check "launch: actor $id on n3" has "$out" "n3 'cd graphprox/quickstart && CYCLONEDDS_URI=\"file://\$PWD/cyclonedds-n3.xml\" GRAPHPROX_DDS_DOMAIN=7 nohup /opt/gp/bin/graphprox-actor --config run.textproto --actor-id $id > actor-$id.log"
done
check "launch: four actors" test "$(count "$out" "graphprox-actor --config")" -eq 4
out=$("$src/deploy/launch_hosts.sh" start --learner n1=10.0.0.1,n4=10.0.0.4 --actors n2 \
  --config run.textproto --interface eth0 --rendezvous-port 4000 --dry-run 2>&1)
check "launch: learner rank 0 on n1" has "$out" "--run-dir run   --rank 0 --world-size 2 --rendezvous 10.0.0.1:4000 --rank-address 10.0.0.1 > learner.log"
check "launch: learner rank 1 on n4" has "$out" "--run-dir run   --rank 1 --world-size 2 --rendezvous 10.0.0.1:4000 --rank-address 10.0.0.4 > learner-1.log"
check "launch: every host a peer" has "$out" "--peers 10.0.0.1,10.0.0.4,n2 "
status=0
"$src/deploy/launch_hosts.sh" start --learner n1 --actors n2 --config run.textproto --rendezvous-port 0 --dry-run > /dev/null 2>&1 || status=$?
check "launch: a bad --rendezvous-port exits 2" test "$status" -eq 2
out=$("$src/deploy/launch_hosts.sh" start --learner n1 --actors n2 --config run.textproto --dry-run 2>&1)
check "launch: --interface auto asks each host's route" has "$out" "ip -o route get"
status=0
"$src/deploy/launch_hosts.sh" start --actors n2 --config run.textproto --dry-run > /dev/null 2>&1 || status=$?
check "launch: no --learner exits 2" test "$status" -eq 2
status=0
"$src/deploy/launch_hosts.sh" start --learner n1 --actors n2 --config missing.textproto --dry-run > /dev/null 2>&1 || status=$?
check "launch: a missing config exits 2" test "$status" -eq 2

# ------------------------------------------------------------------ graphprox.sbatch
mkdir -p fake
# shellcheck disable=SC2016 # the stand-in's own $1 and $2
printf '#!/bin/sh\n[ "$1 $2" = "show hostnames" ] && printf "c1\\nc2\\nc3\\n"\n' > fake/scontrol
chmod +x fake/scontrol
out=$(PATH="$work/fake:$PATH" SLURM_JOB_ID=42 SLURM_JOB_NODELIST='c[1-3]' SLURM_SUBMIT_DIR="$work" \
  SLURM_CPUS_PER_TASK=4 GRAPHPROX_DRY_RUN=1 GRAPHPROX_ACTORS_PER_NODE=2 GRAPHPROX_LEARNER_ARGS=--resume \
  bash "$src/deploy/slurm/graphprox.sbatch" run.textproto 2>&1)
check "sbatch: learner on the first node" has "$out" "ROLE=learner ROUTE_TO=c2 srun --nodes=1 --ntasks=1 --ntasks-per-node=1 --nodelist=c1 --cpus-per-task=4"
check "sbatch: learner flags" has "$out" "learner --resume"
check "sbatch: actors on the others" has "$out" "ROLE=actor ROUTE_TO=c1 srun --nodes=2 --ntasks=4 --ntasks-per-node=2 --cpus-per-task=4 --exclude=c1"
check "sbatch: nothing made by a dry run" test ! -e runs
out=$(PATH="$work/fake:$PATH" SLURM_JOB_ID=42 SLURM_JOB_NODELIST='c[1-3]' SLURM_SUBMIT_DIR="$work" \
  GRAPHPROX_DRY_RUN=1 GRAPHPROX_LEARNER_NODES=2 bash "$src/deploy/slurm/graphprox.sbatch" run.textproto 2>&1)
check "sbatch: two learner ranks on the first two nodes" has "$out" "ROLE=learner ROUTE_TO=c3 srun --nodes=2 --ntasks=2 --ntasks-per-node=1 --nodelist=c1,c2"
check "sbatch: actors on the node left" has "$out" "ROLE=actor ROUTE_TO=c1 srun --nodes=1 --ntasks=1 --ntasks-per-node=1 --cpus-per-task=1 --exclude=c1,c2"
status=0
PATH="$work/fake:$PATH" SLURM_JOB_ID=42 SLURM_JOB_NODELIST='c[1-3]' SLURM_SUBMIT_DIR="$work" GRAPHPROX_DRY_RUN=1 \
  GRAPHPROX_LEARNER_NODES=3 bash "$src/deploy/slurm/graphprox.sbatch" run.textproto > /dev/null 2>&1 || status=$?
check "sbatch: no node left for actors exits 2" test "$status" -eq 2
status=0
PATH="$work/fake:$PATH" SLURM_JOB_ID=42 SLURM_JOB_NODELIST=c1 SLURM_SUBMIT_DIR="$work" GRAPHPROX_DRY_RUN=1 \
  bash "$src/deploy/slurm/graphprox.sbatch" > /dev/null 2>&1 || status=$?
check "sbatch: no config exits 2" test "$status" -eq 2

if ((failures)); then
  echo "$failures check(s) failed"
  echo "--- last launcher/sbatch output:"
  echo "$out"
  exit 1
fi
echo PASS
