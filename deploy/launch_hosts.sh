#!/usr/bin/env bash
# Starts one GraphProx run on several hosts over ssh: the learner on one host
# (or data-parallel learner ranks on several), actors on the others
# (README.md, "Run on several machines").
#
#   deploy/launch_hosts.sh start --learner HOST[,HOST...] --actors HOST[,HOST...] --config FILE [options]
#   deploy/launch_hosts.sh status|stop|collect [--state DIR]
#
# HOST is an ssh target, optionally with the address the other hosts reach it
# at: `user@node1` or `node1=10.0.0.1` (default: the target without `user@`).
# Those addresses make the Cyclone peer list.
#
# start: makes each host's Cyclone file from deploy/cyclonedds/multihost.xml.in
# (its interface, the peer list), copies it, the run config and any --copy
# files to --remote-dir on every host, starts the learner and then the actors
# with nohup, and records the pids in the state dir.
#   --learner HOST,...       the learner's host (it may run actors too); with
#                            several, one learner rank on each, rank 0 on the
#                            first (graphprox-learner --rank R --world-size W
#                            --rendezvous ADDRESS0:PORT --rank-address ADDRESS)
#   --rendezvous-port N      the port rank 0 serves the ranks' store on (29500)
#   --actors HOST,...        actor hosts (repeatable); --actors-per-host N (1)
#   --config FILE            the run config (copied; its run_id names the run)
#   --copy FILE              another file the config needs, copied beside it (repeatable)
#   --interface IF|auto      network interface on every host (auto: the one
#                            `ip route get` picks towards the other hosts)
#   --interface-of HOST=IF   per-host override (HOST as given, repeatable)
#   --multicast              discover by multicast as well (one LAN only)
#   --bin-dir DIR            where the binaries are on the hosts (/opt/graphprox/bin)
#   --remote-dir DIR         working dir on the hosts, relative to the login dir
#                            or absolute (graphprox/RUN_ID)
#   --domain N               GRAPHPROX_DDS_DOMAIN for every process
#   --resume                 start the learner with --resume
#   --learner-args "ARGS"    more learner flags (e.g. "--max-wall 3600")
# status: whether each recorded process is alive, and its last log line.
# stop: SIGTERM to the learner (every rank; final checkpoint and export, then
#   it stops the actors), waits up to --timeout S (180), then SIGTERM to actors
#   still running.
# collect: copies the logs and the learner's (rank 0's) metrics.jsonl,
#   summary.json and policy.pt into the state dir.
# Every command: --state DIR (runs/hosts/RUN_ID; `start` prints it), --dry-run
# (print the ssh/scp commands instead of running them), --ssh CMD and --scp CMD
# (the programs used, default `ssh -o BatchMode=yes` and `scp -q -o BatchMode=yes`).
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# usage [STATUS]: to stdout for --help (status 0), else to stderr.
usage() {
  local status=${1:-2}
  ((status == 0)) || exec >&2
  sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"
  exit "$status"
}
die() {
  echo "launch_hosts.sh: $*" >&2
  exit 2
}

[[ $# -ge 1 ]] || usage
action=$1
shift
case "$action" in
  start | status | stop | collect) ;;
  -h | --help) usage 0 ;;
  *) die "unknown command '$action' (start, status, stop, collect)" ;;
esac

learners=() actors=() per_host=1 rendezvous_port=29500 config="" copies=() interface=auto multicast=""
declare -A interface_of=()
bin_dir=/opt/graphprox/bin remote_dir="" domain="" resume="" learner_args=""
state="" dry_run=0 timeout_s=180
ssh_cmd="ssh -o BatchMode=yes" scp_cmd="scp -q -o BatchMode=yes"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --learner) IFS=', ' read -r -a more <<< "${2:?}"; learners+=("${more[@]}"); shift 2 ;;
    --rendezvous-port) rendezvous_port=${2:?}; shift 2 ;;
    --actors) IFS=', ' read -r -a more <<< "${2:?}"; actors+=("${more[@]}"); shift 2 ;;
    --actors-per-host) per_host=${2:?}; shift 2 ;;
    --config) config=${2:?}; shift 2 ;;
    --copy) copies+=("${2:?}"); shift 2 ;;
    --interface) interface=${2:?}; shift 2 ;;
    --interface-of) [[ "${2:?}" == *=* ]] || die "--interface-of takes HOST=IF"
      interface_of[${2%%=*}]=${2#*=}; shift 2 ;;
    --multicast) multicast=--multicast; shift ;;
    --bin-dir) bin_dir=${2:?}; shift 2 ;;
    --remote-dir) remote_dir=${2:?}; shift 2 ;;
    --domain) domain=${2:?}; shift 2 ;;
    --resume) resume=--resume; shift ;;
    --learner-args) learner_args=${2?}; shift 2 ;;
    --state) state=${2:?}; shift 2 ;;
    --timeout) timeout_s=${2:?}; shift 2 ;;
    --dry-run) dry_run=1; shift ;;
    --ssh) ssh_cmd=${2:?}; shift 2 ;;
    --scp) scp_cmd=${2:?}; shift 2 ;;
    -h | --help) usage 0 ;;
    *) die "unknown argument '$1'" ;;
  esac
done
read -r -a ssh_argv <<< "$ssh_cmd"
read -r -a scp_argv <<< "$scp_cmd"

target_of() { echo "${1%%=*}"; }  # ssh target of a HOST spec
address_of() {                   # the address the other hosts reach it at
  if [[ "$1" == *=* ]]; then echo "${1#*=}"; else local t=${1%%=*}; echo "${t#*@}"; fi
}
key_of() { address_of "$1" | tr -c 'A-Za-z0-9._\n-' '_'; }  # for file names

# Runs a command, or prints it with --dry-run (quoted so it can be pasted).
run() {
  if ((dry_run)); then
    local a out="+"
    for a in "$@"; do
      if [[ "$a" =~ ^[A-Za-z0-9_./:=@,+-]+$ ]]; then out+=" $a"; else out+=" '${a//\'/\'\\\'\'}'"; fi
    done
    echo "$out"
  else
    "$@"
  fi
}
on() { # on HOST 'remote shell command' (stdin closed: ssh would eat a loop's input)
  run "${ssh_argv[@]}" "$(target_of "$1")" "$2" < /dev/null
}
copy_to() { # copy_to HOST LOCAL REMOTE_PATH
  run "${scp_argv[@]}" "$2" "$(target_of "$1"):$3" < /dev/null
}
copy_from() { # copy_from HOST REMOTE_PATH LOCAL
  run "${scp_argv[@]}" "$(target_of "$1"):$2" "$3" < /dev/null
}

# ------------------------------------------------------------------ start
if [[ "$action" == start ]]; then
  [[ ${#learners[@]} -gt 0 ]] || die "--learner is required"
  learner=${learners[0]}
  [[ "$rendezvous_port" =~ ^[1-9][0-9]*$ && "$rendezvous_port" -le 65535 ]] ||
    die "--rendezvous-port must be 1..65535, not '$rendezvous_port'"
  [[ ${#actors[@]} -gt 0 ]] || die "--actors is required"
  [[ -f "$config" ]] || die "--config: no such file '$config'"
  [[ "$per_host" =~ ^[1-9][0-9]*$ ]] || die "--actors-per-host must be a positive integer"
  [[ -z "$domain" || "$domain" =~ ^[0-9]+$ ]] || die "--domain must be a number"
  for f in "${copies[@]}"; do [[ -f "$f" ]] || die "--copy: no such file '$f'"; done
  run_id=$(sed -n 's/^[[:space:]]*run_id:[[:space:]]*"\([^"]*\)".*/\1/p' "$config" | head -n 1)
  [[ -n "$run_id" ]] || run_id=graphprox
  remote_dir=${remote_dir:-graphprox/$run_id}
  state=${state:-runs/hosts/$run_id}

  # Every distinct host, learners first; the peer list is their addresses.
  hosts=()
  for h in "${learners[@]}" "${actors[@]}"; do
    [[ " ${hosts[*]} " == *" $h "* ]] || hosts+=("$h")
  done
  peers=""
  for h in "${hosts[@]}"; do peers+="${peers:+,}$(address_of "$h")"; done

  run mkdir -p "$state"
  ((dry_run)) || : > "$state/processes"
  config_name=$(basename "$config")
  rdir=$(printf '%q' "$remote_dir")
  for h in "${hosts[@]}"; do
    key=$(key_of "$h")
    iface=${interface_of[$h]:-$interface}
    if [[ "$iface" == auto ]]; then
      # The interface this host routes to another host of the run through:
      # the learner's host towards the first actor host, the others towards it.
      [[ ${#hosts[@]} -gt 1 ]] || die "one host only: give --interface"
      other=$(address_of "$learner")
      [[ "$h" == "$learner" ]] && other=$(address_of "${hosts[1]}")
      other=$(printf '%q' "$other")  # a name or an address; ip route wants an address
      route_cmd="a=\$(getent ahostsv4 $other | awk 'NR == 1 {print \$1}'); ip -o route get \"\${a:-$other}\""
      if ((dry_run)); then
        on "$h" "$route_cmd"
        iface="IFACE-OF-$key"
      else
        iface=$(on "$h" "$route_cmd" | sed -n 's/.* dev \([^ ]*\).*/\1/p' | head -n 1)
        [[ -n "$iface" ]] || die "could not find the interface of $h towards $other; give --interface"
      fi
    fi
    echo "host $h: interface $iface, peers $peers" >&2
    run "$here/cyclonedds/make_config.sh" --interface "$iface" --peers "$peers" $multicast \
      --out "$state/cyclonedds-$key.xml"
    on "$h" "mkdir -p $rdir"
    copy_to "$h" "$state/cyclonedds-$key.xml" "$remote_dir/cyclonedds-$key.xml"
    copy_to "$h" "$config" "$remote_dir/$config_name"
    for f in "${copies[@]}"; do copy_to "$h" "$f" "$remote_dir/$(basename "$f")"; done
  done

  # nohup and no terminal: the processes outlive the ssh session. Each
  # host's file name carries its key, so a home shared over NFS still works.
  env_of() { # the environment of a process on host $1 (expanded remotely)
    local e
    e="CYCLONEDDS_URI=\"file://\$PWD/cyclonedds-$(key_of "$1").xml\""
    [[ -n "$domain" ]] && e+=" GRAPHPROX_DDS_DOMAIN=$domain"
    echo "$e"
  }
  start_on() { # start_on HOST ROLE ID LOG 'program and flags'
    local h=$1 role=$2 id=$3 log=$4 cmd=$5 pid remote
    remote="cd $rdir && $(env_of "$h") nohup $cmd > $log 2>&1 < /dev/null & echo \$!"
    if ((dry_run)); then
      on "$h" "$remote"
      pid=PID
    else
      pid=$(on "$h" "$remote" | tail -n 1)
      [[ "$pid" =~ ^[0-9]+$ ]] || die "$role $id on $h did not start (got '$pid')"
      echo "$role $id $h $pid $remote_dir $log" >> "$state/processes"
    fi
    echo "started $role $id on $h: pid $pid, log $remote_dir/$log" >&2
  }
  bin=$(printf '%q' "$bin_dir")
  cfg=$(printf '%q' "$config_name")
  world=${#learners[@]}
  for rank in $(seq 0 $((world - 1))); do
    h=${learners[$rank]}
    ranks="" log=learner.log
    if ((world > 1)); then
      ranks="--rank $rank --world-size $world --rendezvous $(printf '%q' "$(address_of "$learner"):$rendezvous_port")"
      ranks+=" --rank-address $(printf '%q' "$(address_of "$h")")"
      ((rank == 0)) || log="learner-$rank.log"
    fi
    start_on "$h" learner "$rank" "$log" \
      "$bin/graphprox-learner --config $cfg --run-dir run $resume $learner_args${ranks:+ $ranks}"
  done
  id=1
  for h in "${actors[@]}"; do
    for _ in $(seq "$per_host"); do
      start_on "$h" actor "$id" "actor-$id.log" "$bin/graphprox-actor --config $cfg --actor-id $id"
      id=$((id + 1))
    done
  done
  ((dry_run)) || printf '%s\n' "${hosts[@]}" > "$state/hosts"
  echo "state in $state: deploy/launch_hosts.sh status|stop|collect --state $state" >&2
  exit 0
fi

# ------------------------------------------------------------------ status, stop, collect
if [[ -z "$state" ]]; then
  [[ -d runs/hosts ]] || die "no --state given and no runs/hosts"
  # The newest run started from here.
  state=$(find runs/hosts -mindepth 1 -maxdepth 1 -type d -printf '%T@ %p\n' | sort -n | tail -n 1 | cut -d' ' -f2-)
fi
[[ -f "$state/processes" ]] || die "no processes recorded in '$state'"

alive() { on "$1" "kill -0 $2 2> /dev/null" > /dev/null 2>&1; }

case "$action" in
  status)
    while read -r role id host pid rdir log; do
      if alive "$host" "$pid"; then s=running; else s=gone; fi
      last=$(on "$host" "tail -n 1 $(printf '%q' "$rdir/$log") 2> /dev/null" || true)
      echo "$role $id on $host pid $pid: $s | $last"
    done < "$state/processes"
    ;;
  stop)
    while read -r role id host pid rdir log; do
      [[ "$role" == learner ]] || continue
      on "$host" "kill -TERM $pid 2> /dev/null" || true
      t=0
      while ((dry_run == 0)) && alive "$host" "$pid" && ((t < timeout_s)); do
        sleep 1
        t=$((t + 1))
      done
    done < "$state/processes"
    # The learner stops its actors; whatever still runs (no learner seen) gets SIGTERM.
    while read -r role id host pid rdir log; do
      [[ "$role" == actor ]] || continue
      if ((dry_run)) || alive "$host" "$pid"; then on "$host" "kill -TERM $pid 2> /dev/null" || true; fi
    done < "$state/processes"
    ;;
  collect)
    while read -r role id host pid rdir log; do
      copy_from "$host" "$rdir/$log" "$state/$log"
      if [[ "$role" == learner && "$id" == 0 ]]; then
        for f in metrics.jsonl summary.json policy.pt; do
          copy_from "$host" "$rdir/run/$f" "$state/$f" || echo "no $f yet on $host" >&2
        done
      fi
    done < "$state/processes"
    echo "collected into $state" >&2
    ;;
esac
