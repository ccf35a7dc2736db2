#!/usr/bin/env bash
# One GraphProx run on a Slurm allocation (README.md, "Run on several
# machines"): the learner on the first node (or learner ranks on the first
# GRAPHPROX_LEARNER_NODES nodes), actors on the others through srun, every process with a Cyclone file made on its node from
# deploy/cyclonedds/multihost.xml.in (unicast discovery, the allocation's
# nodes as peers). Submit from the repository root, which must be on a
# filesystem every node sees:
#
#   sbatch --nodes=3 deploy/slurm/graphprox.sbatch configs/quickstart.textproto [RUN_DIR]
#
# RUN_DIR (default runs/slurm-JOBID) must be shared too. Environment, all optional:
#   GRAPHPROX_BIN          the binaries (default: build/bin of the repository)
#   GRAPHPROX_LEARNER_NODES  data-parallel learner ranks, one per node on the
#                          first nodes (default 1); rank 0 on the first node
#                          serves their store at GRAPHPROX_RENDEZVOUS_PORT (29500)
#   GRAPHPROX_ACTORS_PER_NODE  actors on each actor node (default 1; submit
#                          with --ntasks-per-node of at least that)
#   GRAPHPROX_IFACE        network interface on every node (default: the one
#                          each node routes to the learner's node through)
#   GRAPHPROX_DDS_DOMAIN   the DDS domain (default: the config's)
#   GRAPHPROX_LEARNER_ARGS more learner flags, e.g. "--resume" or "--max-wall 3000"
#   GRAPHPROX_DRY_RUN=1    print the srun commands instead of running them
# Near the time limit Slurm sends SIGTERM (--signal below), which is passed to
# the learner: final checkpoint and policy.pt, then it stops the actors. A
# later job with GRAPHPROX_LEARNER_ARGS=--resume and the same RUN_DIR continues.
#SBATCH --job-name=graphprox
#SBATCH --nodes=3
#SBATCH --ntasks-per-node=1
# Give each task the node's cores (the learner's PPO update and the actors'
# inference use them), e.g. --cpus-per-task=16; both steps pass it on to srun.
#SBATCH --time=02:00:00
#SBATCH --output=graphprox-%j.out
#SBATCH --signal=B:TERM@180
set -euo pipefail

[[ $# -ge 1 ]] || { echo "usage: sbatch deploy/slurm/graphprox.sbatch CONFIG [RUN_DIR]" >&2; exit 2; }
: "${SLURM_JOB_ID:?not inside a Slurm job (submit with sbatch)}"
[[ -f "$1" ]] || { echo "graphprox.sbatch: no config file '$1'" >&2; exit 2; }
src=${SLURM_SUBMIT_DIR:-$PWD}
config=$(realpath "$1")
run_dir=$(realpath -m "${2:-$src/runs/slurm-$SLURM_JOB_ID}")
bin=${GRAPHPROX_BIN:-$src/build/bin}
per_node=${GRAPHPROX_ACTORS_PER_NODE:-1}
dry=${GRAPHPROX_DRY_RUN:-0}

mapfile -t nodes < <(scontrol show hostnames "$SLURM_JOB_NODELIST")
world=${GRAPHPROX_LEARNER_NODES:-1}
[[ "$world" =~ ^[1-9][0-9]*$ ]] || { echo "graphprox.sbatch: GRAPHPROX_LEARNER_NODES must be a positive integer, not '$world'" >&2; exit 2; }
if [[ ${#nodes[@]} -lt $((world + 1)) ]]; then
  echo "graphprox.sbatch: needs at least $((world + 1)) nodes ($world for the learner, one for actors; one host: graphprox train)" >&2
  exit 2
fi
learner_node=${nodes[0]}
learner_nodes=("${nodes[@]:0:$world}")
actor_nodes=("${nodes[@]:$world}")
peers=$(IFS=,; echo "${nodes[*]}")
n_actors=$((${#actor_nodes[@]} * per_node))
echo "graphprox: learner on ${learner_nodes[*]}, $n_actors actors on ${actor_nodes[*]}, run dir $run_dir"
((dry)) || mkdir -p "$run_dir/logs"

# What every task runs on its node: make this node's Cyclone file (named by
# node and task, so tasks sharing a node never write the same file), then
# exec the service. ROUTE_TO picks the interface: towards the learner's node,
# or from the learner's node towards the first actor node.
# shellcheck disable=SC2016 # expanded by the task's shell on its node
node_task='set -euo pipefail
host=$(hostname -s)
iface=${GRAPHPROX_IFACE:-}
if [[ -z "$iface" ]]; then
  addr=$(getent ahostsv4 "$ROUTE_TO" | awk "NR == 1 {print \$1}")
  iface=$(ip -o route get "${addr:-$ROUTE_TO}" | sed -n "s/.* dev \([^ ]*\).*/\1/p")
fi
xml="$RUN_DIR/logs/cyclonedds-$host-$ROLE-$SLURM_PROCID.xml"
"$SRC/deploy/cyclonedds/make_config.sh" --interface "$iface" --peers "$PEERS" --out "$xml"
export CYCLONEDDS_URI="file://$xml"
if [[ "$ROLE" == actor ]]; then
  exec "$BIN/graphprox-actor" --config "$CONFIG" --actor-id $((SLURM_PROCID + 1)) > "$RUN_DIR/logs/actor-$((SLURM_PROCID + 1)).log" 2>&1
fi
log="$RUN_DIR/logs/learner.log"
ranks=()
if ((WORLD > 1)); then
  # Rank R on the R-th learner node; the ranks connect on this interface.
  own=$(ip -o -4 addr show dev "$iface" | awk "NR == 1 {sub(/\/.*/, \"\", \$4); print \$4}")
  ranks=(--rank "$SLURM_PROCID" --world-size "$WORLD" --rendezvous "$RENDEZVOUS" --rank-address "$own")
  ((SLURM_PROCID == 0)) || log="$RUN_DIR/logs/learner-$SLURM_PROCID.log"
fi
exec "$BIN/graphprox-learner" --config "$CONFIG" --run-dir "$RUN_DIR" "${ranks[@]}" "$@" > "$log" 2>&1'

rendezvous_addr=$(getent ahostsv4 "$learner_node" | awk 'NR == 1 {print $1}' || true)
export SRC="$src" CONFIG="$config" RUN_DIR="$run_dir" BIN="$bin" PEERS="$peers" WORLD="$world"
export RENDEZVOUS="${rendezvous_addr:-$learner_node}:${GRAPHPROX_RENDEZVOUS_PORT:-29500}"
launch() { # launch ROLE ROUTE_TO SRUN-FLAGS... -- ARGS...
  local role=$1 route_to=$2
  shift 2
  local flags=()
  while [[ $1 != -- ]]; do flags+=("$1"); shift; done
  shift
  if ((dry)); then
    echo "+ ROLE=$role ROUTE_TO=$route_to srun ${flags[*]} bash -c '<node task>' $role $*"
    return
  fi
  ROLE=$role ROUTE_TO=$route_to srun "${flags[@]}" bash -c "$node_task" "$role" "$@" &
}

read -r -a learner_args <<< "${GRAPHPROX_LEARNER_ARGS:-}"
cpus=${SLURM_CPUS_PER_TASK:-1}
learner_list=$(IFS=,; echo "${learner_nodes[*]}")
launch learner "${actor_nodes[0]}" --nodes="$world" --ntasks="$world" --ntasks-per-node=1 \
  --nodelist="$learner_list" --cpus-per-task="$cpus" --kill-on-bad-exit=1 -- "${learner_args[@]}"
learner_step=$!
# Actors on the remaining nodes, one step; each task's actor id is SLURM_PROCID + 1.
launch actor "$learner_node" --nodes="${#actor_nodes[@]}" --ntasks="$n_actors" \
  --ntasks-per-node="$per_node" --cpus-per-task="$cpus" --exclude="$learner_list" --
actors_step=$!
((dry)) && exit 0

# Slurm's SIGTERM (time limit, scancel --signal=TERM --batch) goes to the
# learner; srun forwards it to the task.
trap 'echo "graphprox: SIGTERM, stopping the learner"; kill -TERM "$learner_step" 2> /dev/null || true' TERM
status=0
while true; do
  wait "$learner_step" && status=0 || status=$?
  # wait returns above 128 when a trapped signal interrupted it: keep waiting.
  kill -0 "$learner_step" 2> /dev/null || break
done
echo "graphprox: learner ended with status $status"
# The learner stops the actors at the end of a run; bound the wait anyway.
for _ in $(seq 60); do
  kill -0 "$actors_step" 2> /dev/null || break
  sleep 1
done
if kill -0 "$actors_step" 2> /dev/null; then
  echo "graphprox: actors still running 60 s after the learner, sending SIGTERM"
  kill -TERM "$actors_step" 2> /dev/null || true
fi
wait "$actors_step" || true
exit "$status"
