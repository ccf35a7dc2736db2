#!/usr/bin/env bash
# Training across four "hosts": network namespaces joined by a bridge, two
# learner ranks in h1 and h2 (rank 0 in h1 serves their store; gradients go
# between them over Gloo) and one actor each in h3 and h4, every process with
# a Cyclone config made from deploy/cyclonedds/multihost.xml.in (the host's
# interface, multicast off, the four addresses as peers). Passes when the
# learner finishes its env-step budget (exit 0, policy.pt written) with
# chunks from both actors trained by both ranks, the four processes were in
# four different network namespaces, none of them joined the DDS multicast
# group, and the traffic went through the bridge.
#
#   tests/multihost_netns_test.sh BIN_DIR SOURCE_DIR [--via-launcher]
#
# With --via-launcher the processes are started by deploy/launch_hosts.sh
# instead (its Cyclone files, the interface found by `ip route get`), with
# stand-ins for ssh and scp that enter a namespace and copy into a per-host
# folder; `graphprox monitor` in h3 must see the learner's status, then the
# run is ended by `launch_hosts.sh stop` (SIGTERM to the learner) and its
# files fetched by `collect`.
#
# Needs root (ip netns); exits 77 (ctest: skipped) when it cannot make
# namespaces. Nothing is added to the caller's namespace: the bridge lives in
# a namespace of its own, addresses exist only inside the host namespaces.
# Everything made is removed on every path (trap), and every wait is bounded.
set -euo pipefail

if [[ $# -lt 2 || $# -gt 3 || ($# -eq 3 && "$3" != --via-launcher) ]]; then
  echo "usage: $0 BIN_DIR SOURCE_DIR [--via-launcher]" >&2
  exit 2
fi
bin_dir=$1
src_dir=$2
via_launcher=0
[[ $# -eq 3 ]] && via_launcher=1
budget=${GP_MULTIHOST_BUDGET:-6144} # env steps: a run of seconds, not minutes
# Through the launcher the run is stopped by SIGTERM after this many steps.
stop_after=${GP_MULTIHOST_STOP_AFTER:-1536}
((via_launcher)) && budget=100000000
run_limit_s=${GP_MULTIHOST_LIMIT:-150} # the learner's wall-time bound (below ctest's TIMEOUT)

skip() {
  echo "SKIP: $*"
  exit 77
}

[[ $(id -u) -eq 0 ]] || skip "needs root to create network namespaces (ip netns)"
command -v ip > /dev/null || skip "iproute2 ('ip') is not installed"
needed=(graphprox-learner graphprox-actor)
((via_launcher)) && needed+=(graphprox)
for b in "${needed[@]}"; do
  [[ -x "$bin_dir/$b" ]] || { echo "FAIL: $bin_dir/$b not found" >&2; exit 1; }
done

# Namespaces of an earlier run that was killed outright (SIGKILL, e.g. a
# ctest timeout: no trap ran), removed once their owner is gone and they
# are empty.
for ns in $(ip netns list 2> /dev/null | awk '{print $1}' | grep -E '^gp-mh[0-9]+-(sw|h[1234])$' || true); do
  owner=${ns#gp-mh}
  owner=${owner%%-*}
  if ! kill -0 "$owner" 2> /dev/null && [[ -z "$(ip netns pids "$ns" 2> /dev/null)" ]]; then
    ip netns del "$ns" 2> /dev/null && echo "removed $ns, left by an earlier run"
  fi
done

# Unique per run (pid) so parallel runs never collide; netns names are files
# in /run/netns, interface names are per namespace, so only these need to be.
tag="gp-mh$$"
sw="$tag-sw"
hosts=("$tag-h1" "$tag-h2" "$tag-h3" "$tag-h4")
subnet="10.77.$(($$ % 250 + 1))"
domain=$((30 + $$ % 190))
run_id="multihost-$$"
rendezvous_port=$((20000 + $$ % 9000)) # rank 0's store, on h1's address
work=$(mktemp -d "${TMPDIR:-/tmp}/gp-multihost.XXXXXX")

created=()    # namespaces to remove
started=()    # pids of the processes this test started
cleanup() {
  local rc=$?
  set +e
  trap - EXIT INT TERM
  # SIGTERM first: the services then delete their DDS entities and exit.
  for pid in "${started[@]}"; do kill -TERM "$pid" 2> /dev/null; done
  for _ in $(seq 50); do
    local alive=0
    for pid in "${started[@]}"; do kill -0 "$pid" 2> /dev/null && alive=1; done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for pid in "${started[@]}"; do kill -KILL "$pid" 2> /dev/null; done
  local ns p
  for ns in "${created[@]}"; do
    # Anything still inside one of our namespaces was started by this test.
    for p in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$p" 2> /dev/null; done
    ip netns del "$ns" 2> /dev/null || echo "warning: could not remove namespace $ns" >&2
  done
  if [[ $rc -ne 0 && $rc -ne 77 ]]; then
    local f
    while IFS= read -r f; do
      echo "----- ${f#"$work"/} (last 40 lines)"
      tail -n 40 "$f"
    done < <(find "$work" -name '*.log' -not -path "$work/state/*" | sort)
    echo "(logs kept in $work)"
  else
    rm -rf "$work"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# ------------------------------------------------------------------ network
if ! err=$(ip netns add "$sw" 2>&1); then
  skip "cannot create a network namespace (ip netns add: $err)"
fi
created+=("$sw")
ip -n "$sw" link set lo up
ip -n "$sw" link add br0 type bridge
ip -n "$sw" link set br0 up
for i in 1 2 3 4; do
  ns=${hosts[$((i - 1))]}
  ip netns add "$ns"
  created+=("$ns")
  ip -n "$ns" link set lo up
  # Both ends are made inside our namespaces: p<i> on the bridge, eth0 in the host.
  ip -n "$sw" link add "p$i" type veth peer name eth0 netns "$ns"
  ip -n "$sw" link set "p$i" master br0 up
  ip -n "$ns" addr add "$subnet.$i/24" dev eth0
  ip -n "$ns" link set eth0 up
done
# The caller's namespace must not have gained any of it.
if ip -o addr show | grep -qF "inet $subnet."; then
  fail "an address of $subnet.0/24 showed up outside the namespaces"
fi
for ns in "${hosts[@]}"; do
  links=$(ip -n "$ns" -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | sort | tr '\n' ' ')
  [[ "$links" == "eth0 lo " ]] || fail "$ns has interfaces '$links', expected only eth0 and lo"
done

# One Cyclone file per host from the template, as deploy/ makes them.
peers="$subnet.1,$subnet.2,$subnet.3,$subnet.4"
for i in 1 2 3 4; do
  "$src_dir/deploy/cyclonedds/make_config.sh" --interface eth0 --peers "$peers" \
    --out "$work/cyclonedds-h$i.xml"
  grep -q "<AllowMulticast>false</AllowMulticast>" "$work/cyclonedds-h$i.xml" ||
    fail "the rendered Cyclone config does not turn multicast off"
done

# A tiny run (the shape of tests/training_e2e_test.cc's).
robots=4
cat > "$work/run.textproto" << EOF
run_id: "$run_id"
map { warehouse { width: 16 height: 12 } }
robots: $robots
sim { max_steps: 48 }
actor { envs: 2 chunk_steps: 16 }
ppo { batch_chunks: 4 epochs: 2 minibatches: 2 env_step_budget: $budget }
EOF

bridge_bytes() { # rx+tx bytes of bridge port p$1
  ip netns exec "$sw" sh -c "cat /sys/class/net/p$1/statistics/rx_bytes /sys/class/net/p$1/statistics/tx_bytes" |
    awk '{s += $1} END {print s}'
}
declare -A bytes_before
for i in 1 2 3 4; do bytes_before[$i]=$(bridge_bytes "$i"); done

# ------------------------------------------------------------------ the run
# Waits (bounded) for a pid; sets $status to its exit status (127 for a pid
# that is not our child) or "timeout". Not in $(...): a subshell cannot wait
# for our children.
wait_bounded() { # wait_bounded PID SECONDS
  local pid=$1 limit=$2 t=0
  while kill -0 "$pid" 2> /dev/null; do
    if ((t >= limit * 10)); then
      status=timeout
      return
    fi
    sleep 0.1
    t=$((t + 1))
  done
  status=0
  wait "$pid" 2> /dev/null || status=$?
}

t0=$(date +%s.%N)
if ((via_launcher == 0)); then
  # Started through `env` so the pid we hold is the service's own (ip netns
  # exec and env both exec in place).
  start_in() { # start_in HOST_INDEX LOG PROGRAM ARGS...
    local i=$1 log=$2
    shift 2
    ip netns exec "${hosts[$((i - 1))]}" env \
      CYCLONEDDS_URI="file://$work/cyclonedds-h$i.xml" GRAPHPROX_DDS_DOMAIN="$domain" \
      "$@" > "$log" 2>&1 &
    started+=("$!")
  }
  for rank in 0 1; do
    log=$work/learner.log
    ((rank == 0)) || log=$work/learner-1.log
    start_in $((rank + 1)) "$log" "$bin_dir/graphprox-learner" --config "$work/run.textproto" \
      --run-dir "$work/run-$rank" --max-wall "$run_limit_s" --rank "$rank" --world-size 2 \
      --rendezvous "$subnet.1:$rendezvous_port" --rank-address "$subnet.$((rank + 1))"
  done
  start_in 3 "$work/actor1.log" "$bin_dir/graphprox-actor" --config "$work/run.textproto" --actor-id 1
  start_in 4 "$work/actor2.log" "$bin_dir/graphprox-actor" --config "$work/run.textproto" --actor-id 2
  learner_log=$work/learner.log
  rank1_log=$work/learner-1.log
  actor_logs=("" "$work/actor1.log" "$work/actor2.log")
  run="$work/run-0"
  cyclone_h1="$work/cyclonedds-h1.xml"
else
  # Stand-ins: "ssh HOST CMD" runs CMD in namespace HOST from its home folder,
  # "scp SRC DST" copies between HOST:PATH (PATH under that home) and here.
  # shellcheck disable=SC2016 # the stand-ins' own variables
  printf '%s\n' '#!/usr/bin/env bash' 'set -euo pipefail' 'host=$1' 'shift' \
    "cd \"$work/home/\$host\"" 'exec ip netns exec "$host" sh -c "$*"' > "$work/fake-ssh"
  # shellcheck disable=SC2016
  printf '%s\n' '#!/usr/bin/env bash' 'set -euo pipefail' \
    "map() { if [[ \"\$1\" == *:* ]]; then echo \"$work/home/\${1%%:*}/\${1#*:}\"; else echo \"\$1\"; fi; }" \
    'cp "$(map "$1")" "$(map "$2")"' > "$work/fake-scp"
  chmod +x "$work/fake-ssh" "$work/fake-scp"
  specs=()
  for i in 1 2 3 4; do
    mkdir -p "$work/home/${hosts[$((i - 1))]}"
    specs+=("${hosts[$((i - 1))]}=$subnet.$i")
  done
  launch=("$src_dir/deploy/launch_hosts.sh")
  common=(--state "$work/state" --ssh "$work/fake-ssh" --scp "$work/fake-scp")
  "${launch[@]}" start --learner "${specs[0]},${specs[1]}" --actors "${specs[2]},${specs[3]}" \
    --config "$work/run.textproto" --bin-dir "$bin_dir" --domain "$domain" \
    --rendezvous-port "$rendezvous_port" \
    --learner-args "--max-wall $run_limit_s" "${common[@]}" > "$work/launch.log" 2>&1 ||
    fail "launch_hosts.sh start failed: $(cat "$work/launch.log")"
  while read -r _ _ _ pid _ _; do started+=("$pid"); done < "$work/state/processes"
  [[ ${#started[@]} -eq 4 ]] || fail "launch_hosts.sh recorded ${#started[@]} processes, expected 4"
  remote="graphprox/$run_id"
  learner_log="$work/home/${hosts[0]}/$remote/learner.log"
  rank1_log="$work/home/${hosts[1]}/$remote/learner-1.log"
  actor_logs=("" "$work/home/${hosts[2]}/$remote/actor-1.log" "$work/home/${hosts[3]}/$remote/actor-2.log")
  run="$work/home/${hosts[0]}/$remote/run"
  cyclone_h1="$work/home/${hosts[0]}/$remote/cyclonedds-$subnet.1.xml"
  grep -q '<NetworkInterface name="eth0"/>' "$cyclone_h1" ||
    fail "the launcher did not find eth0 as the learner host's interface"
fi
learner=${started[0]}
rank1=${started[1]}
actor1=${started[2]}
actor2=${started[3]}

# Each process in its own network namespace, none in ours.
sleep 0.5
declare -A seen_ns
own_ns=$(readlink /proc/$$/ns/net)
for who in "learner:$learner:1" "rank1:$rank1:2" "actor1:$actor1:3" "actor2:$actor2:4"; do
  IFS=: read -r name pid i <<< "$who"
  ns=$(readlink "/proc/$pid/ns/net") || fail "$name (pid $pid) exited at once"
  [[ "$ns" != "$own_ns" ]] || fail "$name runs in the test's own network namespace"
  [[ -z "${seen_ns[$ns]:-}" ]] || fail "$name shares a network namespace with ${seen_ns[$ns]}"
  seen_ns[$ns]=$name
  named=$(ip netns identify "$pid")
  [[ "$named" == "${hosts[$((i - 1))]}" ]] || fail "$name is in namespace '$named', expected ${hosts[$((i - 1))]}"
  echo "$name: pid $pid in namespace $named ($ns), address $subnet.$i"
done

# Multicast really off: once DDS is up in each process, no namespace has
# joined Cyclone's discovery group or bound its multicast port.
wait_for_line() { # wait_for_line FILE PATTERN SECONDS
  local t=0
  until grep -q -- "$2" "$1" 2> /dev/null; do
    ((t < $3 * 10)) || fail "no '$2' in $(basename "$1") within $3 s"
    sleep 0.1
    t=$((t + 1))
  done
}
wait_for_line "$learner_log" "policy version 0 published" 60
wait_for_line "$rank1_log" "learner rank 1 of 2: joined at policy version 0" 60
wait_for_line "${actor_logs[1]}" "actor 1 of run" 60
wait_for_line "${actor_logs[2]}" "actor 2 of run" 60
spdp_port=$((7400 + 250 * domain))
for ns in "${hosts[@]}"; do
  if ip -n "$ns" maddr show dev eth0 | grep -q "239\.255\.0\.1"; then
    fail "$ns joined the DDS multicast group 239.255.0.1"
  fi
  if ip netns exec "$ns" ss -uanH | awk '{print $4}' | grep -q ":$spdp_port\$"; then
    fail "$ns has the DDS multicast discovery port $spdp_port open"
  fi
done
echo "multicast off: no namespace joined 239.255.0.1 or opened UDP $spdp_port"

if ((via_launcher == 0)); then
  wait_bounded "$learner" $((run_limit_s + 30))
  t1=$(date +%s.%N)
  [[ "$status" == 0 ]] || fail "learner ended with '$status'"
  # Rank 1 ends with rank 0; the learner tells the actors to stop.
  for a in "$rank1" "$actor1" "$actor2"; do
    wait_bounded "$a" 20
    [[ "$status" == 0 ]] || fail "actor pid $a ended with '$status'"
  done
  end_reason="env-step budget reached"
else
  # Train a little, check `status`, then `stop`: SIGTERM to the learner.
  steps=0
  for _ in $(seq $((run_limit_s * 5))); do
    steps=$(tail -n 1 "$run/metrics.jsonl" 2> /dev/null | sed -n 's/.*"env_steps": *\([0-9]*\).*/\1/p' || true)
    ((${steps:-0} >= stop_after)) && break
    kill -0 "$learner" 2> /dev/null || fail "the learner ended before it was stopped"
    sleep 0.2
  done
  ((${steps:-0} >= stop_after)) || fail "no $stop_after env steps within $run_limit_s s"
  # `graphprox monitor` on another host (actor 2's) sees the learner's status.
  mon=$(ip netns exec "${hosts[2]}" env GRAPHPROX_DDS_DOMAIN="$domain" \
    CYCLONEDDS_URI="file://$work/home/${hosts[2]}/$remote/cyclonedds-$subnet.3.xml" \
    timeout 60 "$bin_dir/graphprox" monitor --run-id "$run_id" --once --json --timeout 30 2>&1) ||
    fail "graphprox monitor in ${hosts[2]} failed: $mon"
  grep -q "\"run_id\": *\"$run_id\"" <<< "$mon" || fail "graphprox monitor printed no status: $mon"
  echo "graphprox monitor in ${hosts[2]}: $(grep -o '"env_steps": *[0-9]*' <<< "$mon" | head -n 1)"
  st=$("${launch[@]}" status "${common[@]}" 2>&1)
  echo "$st"
  [[ $(grep -c ": running |" <<< "$st") -eq 4 ]] || fail "launch_hosts.sh status did not show 4 running"
  "${launch[@]}" stop --timeout 60 "${common[@]}" || fail "launch_hosts.sh stop failed"
  t1=$(date +%s.%N)
  # Not our children (nohup under the stand-in ssh): no exit status to read.
  for pid in "$learner" "$rank1" "$actor1" "$actor2"; do
    wait_bounded "$pid" 20
    [[ "$status" != timeout ]] || fail "pid $pid still runs after stop"
  done
  "${launch[@]}" collect "${common[@]}" || fail "launch_hosts.sh collect failed"
  for f in learner.log learner-1.log actor-1.log actor-2.log metrics.jsonl summary.json policy.pt; do
    [[ -s "$work/state/$f" ]] || fail "collect did not fetch $f"
  done
  end_reason="signal 15"
fi

# ------------------------------------------------------------------ checks
[[ -s "$run/policy.pt" ]] || fail "no policy.pt in the run dir"
grep -q "CYCLONEDDS_URI=file://$cyclone_h1" "$learner_log" ||
  fail "the learner did not use its Cyclone file"
grep -q "finishing: $end_reason" "$learner_log" || fail "the learner did not end on '$end_reason'"
last=$(tail -n 1 "$run/metrics.jsonl")
field() { # a number from the last status line
  sed -n "s/.*\"$1\": *\([0-9.e+-]*\).*/\1/p" <<< "$last"
}
env_steps=$(field env_steps)
chunks=$(field chunks_received)
wall=$(field wall_s)
sps=$(field samples_per_s)
min_steps=$budget
((via_launcher)) && min_steps=$stop_after
[[ -n "$env_steps" && "$env_steps" -ge "$min_steps" ]] || fail "env_steps '$env_steps' below $min_steps"
[[ -n "$chunks" && "$chunks" -gt 0 ]] || fail "chunks_received is '$chunks'"
# Both ranks trained a share, and rank 1 came from h2's address.
rank_trained=$(/usr/bin/python3 -c 'import json, sys
s = json.loads(sys.argv[1])
print(" ".join(str(r.get("chunks_trained", 0)) for r in s.get("ranks", [])))' "$last")
read -r -a per_rank <<< "$rank_trained"
[[ ${#per_rank[@]} -eq 2 ]] || fail "the status lists ${#per_rank[@]} learner ranks, expected 2"
for r in 0 1; do
  ((per_rank[r] > 0)) || fail "learner rank $r trained no chunk"
done
grep -q "learner rank 1 done" "$rank1_log" || fail "rank 1 did not end cleanly"
grep -q "joining the ranks at $subnet.1:$rendezvous_port (this rank's address $subnet.2)" "$rank1_log" ||
  fail "rank 1 did not join rank 0 at $subnet.1:$rendezvous_port from $subnet.2"
echo "learner ranks: chunks trained ${per_rank[*]}"

for id in 1 2; do
  sent=$(sed -n "s/.*actor $id stops .*: \([0-9]*\) chunks sent.*/\1/p" "${actor_logs[$id]}")
  [[ -n "$sent" && "$sent" -gt 0 ]] || fail "actor $id sent no chunks (log: '$sent')"
  # The learner saw this actor by heartbeat, with the pid we started in h$((id + 2)).
  pid=${started[$((id + 1))]} # after the two learner ranks
  grep -q "actor $id joined: host .*, pid $pid\$" "$learner_log" ||
    fail "the learner never logged actor $id (pid $pid) joining"
  got=$(sed -n "s/.*\"$id\": *\([0-9]*\).*/\1/p" "$run/summary.json" | head -n 1)
  [[ -n "$got" && "$got" -gt 0 ]] || fail "summary.json has no chunks from actor $id"
  echo "actor $id: $sent chunks sent, $got received by the learner"
done

for i in 1 2 3 4; do
  delta=$(($(bridge_bytes "$i") - bytes_before[$i]))
  ((delta > 10000)) || fail "bridge port p$i carried only $delta bytes"
  echo "bridge port p$i (${hosts[$((i - 1))]}): $delta bytes"
done

echo "started at $(date -d "@$t0" +%T.%3N), learner gone at $(date -d "@$t1" +%T.%3N); the learner's log:"
grep -E "dds: domain|published|joined|finishing|final checkpoint|chunks received by actor" "$learner_log"
run_s=$(awk -v a="$t0" -v b="$t1" 'BEGIN {printf "%.1f", b - a}')
rates=$(awk -v s="$env_steps" -v w="$wall" -v r="$robots" \
  'BEGIN {if (w > 0) printf "%.0f env-steps/s, %.0f robot-transitions/s", s / w, s * r / w; else print "n/a"}')
echo "multihost run: learner ended ($end_reason) ${run_s} s after the start (learner wall_s $wall):" \
  "$env_steps env steps, $rates over the learner's wall time, $chunks chunks received," \
  "samples_per_s of the last status $sps"
echo "PASS"
