#!/usr/bin/env bash
# Regenerates RESULTS.md from the committed policies (policies/):
# every evaluation into results/<section>.json, then the page.
#
#   bash deploy/make_results.sh                 # every section (hours: CBS at 100 robots)
#   bash deploy/make_results.sh paper           # only the named sections, the page from all
#                                               # results/*.json present
#   bash deploy/make_results.sh learned         # the learned policies of every section, no planners
#   bash deploy/make_results.sh report          # only the page
#   bash deploy/make_results.sh search          # LaCAM, LaCAM* and PIBT over the policy (issue 19)
#   bash deploy/make_results.sh generalisation-ppo  # the general policy after PPO, on the unseen floors
#   bash deploy/make_results.sh generalisation-rl   # PPO alone, no imitation (policies/floors-graphprox-rl),
#                                               # on the unseen floors
#   bash deploy/make_results.sh general         # the committed general policy (policies/graphprox),
#                                               # alone and under PIBT, on the unseen floors and the paper's
#   bash deploy/make_results.sh mappo           # the committed MAPPO baseline (policies/mappo),
#                                               # alone and under PIBT, on the same floors
#   bash deploy/make_results.sh stage-NAME      # a stage that is not the default,
#                                               # policies/floors-graphprox-NAME, alone on the same floors,
#                                               # into results/stage-NAME/, not on the page
#   bash deploy/make_results.sh pibt-order      # stage-pibt-order, the sixth stage
#   bash deploy/make_results.sh lifelong        # lifelong throughput (issue 21)
#   bash deploy/make_results.sh pp              # prioritised planning on the paper's, scale and unseen floors
#   bash deploy/make_results.sh pibt            # the planner files with a PIBT row, but CBS at 100
#                                               # robots (scale100-pibt holds that section's PIBT)
# Sections: paper (40x40, 30 robots), scale100 (40x40, 100 robots), cbs100
# (CBS with the paper's 5-minute limit, 20 episodes), movingai100 and
# movingai300 (zero-shot on the MovingAI warehouse map against PIBT), and the
# floors of issue 18 that no policy trained on (configs/generalisation/):
# gen-warehouse40-aisle1-100, gen-rooms32-60, gen-random32-100,
# gen-warehouse1300-195 and gen-movingai-warehouse-300-random-2..5
# (`generalisation` runs them all); search-warehouse40-100 and
# search-warehouse40-100-standard (LaCAM under each goal rule) and
# search-warehouse1300-195-standard (LaCAM, LaCAM* and graphprox+lacam at 15% density),
# search-movingai300-standard and search-movingai1000-standard (LaCAM at MovingAI scale), and
# graphprox+pibt on the MovingAI sections (`search` runs them all);
# lifelong-warehouse1300-32..192 (throughput against robots, goals on shelf
# faces) and lifelong-robot-runners-maze40 and -warehouse2500 (the Robot
# Runners examples under both task assigners; `lifelong` runs them all).
# Needs a build (build/bin/graphprox).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=build/bin/graphprox
[[ -x $bin ]] || { echo "build first: $bin not found" >&2; exit 1; }
pol=policies
# The second-stage policies (routing around parked robots); the first stage
# they started from is in the same folder, and its results in RESULTS.md's
# notes.
gp="graphprox=$pol/warehouse40-30-graphprox-parked/policy.pt"
mappo="mappo=$pol/warehouse40-30-mappo-parked/policy.pt"
# The general policy in the making (issue 18): imitation of PIBT on a new
# floor every episode. Its decoding is the one its file records.
general="graphprox=$pol/floors-graphprox-imitation/policy.pt"
# Its second stage, PPO from it (issue 18), shown beside it as
# "graphprox (imitation then PPO)".
general_ppo="graphprox=$pol/floors-graphprox-ppo/policy.pt"
# The same network and PPO settings trained by RL alone, from a fresh
# network (issue 18's "RL only" rows).
general_rl="graphprox=$pol/floors-graphprox-rl/policy.pt"
# The committed general policy, what eval runs without --policy (issue 18):
# its rows are the plain "graphprox" ones of the "Unseen" sections, and the
# earlier stages are labelled by stage.
general_default="graphprox=$pol/graphprox/policy.pt"
# The MAPPO CNN baseline trained on the same floors (issue 18), what eval
# runs for mappo without --policy: rows "mappo" and "mappo+pibt" beside the
# general policy's.
mappo_default="mappo=$pol/mappo/policy.pt"
gen_sections=(gen-warehouse40-aisle1-100 gen-rooms32-60 gen-random32-100 gen-warehouse1300-195
  gen-movingai-warehouse-300-random-2 gen-movingai-warehouse-300-random-3
  gen-movingai-warehouse-300-random-4 gen-movingai-warehouse-300-random-5)
# The policies sample their actions (the decoding their files record, so
# eval's default; argmax deadlocked on a validation seed, seed 2, not an
# evaluation seed; see RESULTS.md).
mkdir -p results

# Planners and learned policies are evaluated apart, on the same tasks (the
# page merges the two files), so a retrained policy does not rerun CBS.
planners() {
  case "$1" in
    paper) $bin eval --method random,cbs,pibt --config configs/warehouse40-30.textproto \
      --episodes 100 --seed 1 --json results/paper-planners.json ;;
    # CBS takes about 50 min here, so PIBT has a file of its own.
    scale100) $bin eval --method random,cbs --config configs/warehouse40-100.textproto \
      --episodes 100 --seed 1 --time-limit 30 --json results/scale100-planners.json
      planners scale100-pibt ;;
    scale100-pibt) $bin eval --method pibt --config configs/warehouse40-100.textproto \
      --episodes 100 --seed 1 --json results/scale100-pibt.json ;;
    cbs100) $bin eval --method cbs --config configs/warehouse40-100.textproto --episodes 20 --seed 1 \
      --time-limit 300 --json results/cbs100.json ;;
    movingai100|movingai300) $bin eval --method random,pibt --config configs/movingai-warehouse-300.textproto \
      --agents "${1#movingai}" --episodes 10 --seed 1 --json "results/$1-planners.json" ;;
    gen-*) $bin eval --method pibt,greedy --config "configs/generalisation/${1#gen-}.textproto" \
      --json "results/$1-planners.json" --quiet ;;
  esac
}
# Prioritised planning (planners/prioritized.h), in files of its own
# (results/<section>-pp.json), on the same tasks as the planners above.
prioritized() {
  case "$1" in
    paper) $bin eval --method pp --config configs/warehouse40-30.textproto --episodes 100 --seed 1 \
      --time-limit 60 --json results/paper-pp.json --quiet ;;
    scale100) $bin eval --method pp --config configs/warehouse40-100.textproto --episodes 100 \
      --seed 1 --time-limit 60 --json results/scale100-pp.json --quiet ;;
    movingai100|movingai300) $bin eval --method pp --config configs/movingai-warehouse-300.textproto \
      --agents "${1#movingai}" --episodes 10 --seed 1 --time-limit 60 --json "results/$1-pp.json" --quiet ;;
    gen-*) $bin eval --method pp --config "configs/generalisation/${1#gen-}.textproto" \
      --time-limit 60 --json "results/$1-pp.json" --quiet ;;
  esac
}
learned() {
  local methods=mappo,graphprox,mappo+shield,graphprox+shield
  case "$1" in
    paper) $bin eval --method $methods --config configs/warehouse40-30.textproto --episodes 100 \
      --seed 1 --policy "$gp" --policy "$mappo" --json results/paper-learned.json ;;
    scale100) $bin eval --method $methods --config configs/warehouse40-100.textproto --episodes 100 \
      --seed 1 --policy "$gp" --policy "$mappo" --json results/scale100-learned.json ;;
    movingai100|movingai300) $bin eval --method mappo,graphprox,graphprox+shield \
      --config configs/movingai-warehouse-300.textproto --agents "${1#movingai}" --episodes 10 \
      --seed 1 --policy "$gp" --policy "$mappo" --json "results/$1-learned.json" ;;
    gen-*) $bin eval --method graphprox,graphprox+shield --config "configs/generalisation/${1#gen-}.textproto" \
      --policy "$general" --json "results/$1-learned.json" --quiet ;;
  esac
}
# Search-based methods (issue 19), in files of their own (results/<section>-search.json).
search_sections=(search-warehouse40-100 search-warehouse40-100-standard
  search-warehouse1300-195-standard search-movingai300-standard search-movingai1000-standard)
search() {
  case "$1" in
    search-warehouse40-100) $bin eval --method lacam --config configs/warehouse40-100.textproto \
      --episodes 100 --seed 1 --time-limit 60 --json results/$1-search.json --quiet ;;
    search-warehouse40-100-standard) $bin eval --method lacam --goal-rule standard \
      --config configs/warehouse40-100.textproto --episodes 100 --seed 1 --time-limit 60 \
      --json results/$1-search.json --quiet ;;
    search-warehouse1300-195-standard)
      $bin eval --method lacam --goal-rule standard --config configs/generalisation/warehouse1300-195.textproto \
        --time-limit 60 --json results/$1-lacam.json --quiet
      $bin eval --method lacam-star --goal-rule standard --config configs/generalisation/warehouse1300-195.textproto \
        --time-limit 10 --json results/$1-search.json --quiet
      $bin eval --method graphprox+lacam --goal-rule standard --config configs/generalisation/warehouse1300-195.textproto \
        --policy "$general" --time-limit 60 --json results/$1-learned.json --quiet ;;
    search-movingai300-standard|search-movingai1000-standard) n=${1#search-movingai}
      $bin eval --method lacam --goal-rule standard --config configs/movingai-warehouse-300.textproto \
        --agents "${n%-standard}" --max-steps 5000 --episodes 10 --seed 1 --time-limit 60 \
        --json "results/$1-search.json" --quiet ;;
    gen-movingai-warehouse-300-random-*) $bin eval --method graphprox+pibt \
      --config "configs/generalisation/${1#gen-}.textproto" --policy "$general" \
      --json "results/$1-search.json" --quiet ;;
  esac
}
# Lifelong operation (issue 21): PIBT, greedy, the committed general policy
# and PIBT over it, on the same seeded goals.
lifelong_robots=(32 64 96 128 160 192)
lifelong_sections=()
for n in "${lifelong_robots[@]}"; do lifelong_sections+=("lifelong-warehouse1300-$n"); done
lifelong_sections+=(lifelong-robot-runners-maze40 lifelong-robot-runners-warehouse2500)
lifelong() {
  case "$1" in
    lifelong-warehouse1300-*) $bin eval --method pibt,greedy,graphprox,graphprox+pibt \
      --config configs/lifelong/warehouse1300-shelves-192.textproto --agents "${1##*-}" \
      --policy "$general_default" --json "results/$1.json" --quiet ;;
    lifelong-robot-runners-*) $bin eval --method pibt,greedy,graphprox,graphprox+pibt \
      --config "configs/lifelong/${1#lifelong-}.textproto" --assigner first_come,nearest \
      --policy "$general_default" --json "results/$1.json" --quiet ;;
  esac
}
learned_ppo() {
  case "$1" in
    gen-*) $bin eval --method graphprox,graphprox+shield --config "configs/generalisation/${1#gen-}.textproto" \
      --policy "$general_ppo" --json "results/$1-ppo.json" --quiet ;;
  esac
}
learned_rl() {
  [[ -f $pol/floors-graphprox-rl/policy.pt ]] || return 0
  case "$1" in
    gen-*) $bin eval --method graphprox --config "configs/generalisation/${1#gen-}.textproto" \
      --policy "$general_rl" --json "results/$1-rl.json" --quiet ;;
  esac
}
# The paper's floor and the unseen ones for a committed general policy:
# `methods` on `policy`, into `out` with {} replaced by the section name.
general_rows() {
  local section=$1 methods=$2 policy=$3 out=${4//\{\}/$1}
  mkdir -p "$(dirname "$out")"
  case "$section" in
    paper) $bin eval --method "$methods" --config configs/warehouse40-30.textproto \
      --episodes 100 --seed 1 --policy "$policy" --json "$out" --quiet ;;
    gen-*) $bin eval --method "$methods" --config "configs/generalisation/${section#gen-}.textproto" \
      --policy "$policy" --json "$out" --quiet ;;
  esac
}
learned_general() { general_rows "$1" graphprox,graphprox+pibt "$general_default" "results/{}-general.json"; }
# A stage that is not the default (RESULTS.md's notes): the policy alone, in a
# folder of its own, not on the page.
stage_rows() {
  local name=$1
  [[ -f $pol/floors-graphprox-$name/policy.pt ]] || { echo "no policy $pol/floors-graphprox-$name" >&2; exit 2; }
  for s in paper "${gen_sections[@]}"; do
    echo "== $s (stage $name)"
    general_rows "$s" graphprox "graphprox=$pol/floors-graphprox-$name/policy.pt" "results/stage-$name/{}.json"
  done
}
mappo_general() {
  [[ -f $pol/mappo/policy.pt ]] || return 0
  general_rows "$1" mappo,mappo+pibt "$mappo_default" "results/{}-mappo.json"
}
all_sections=(paper scale100 cbs100 movingai100 movingai300 "${gen_sections[@]}" "${search_sections[@]}"
  "${lifelong_sections[@]}")
run_section() {
  case "$1" in
    learned) for s in paper scale100 movingai100 movingai300 "${gen_sections[@]}"; do
        echo "== $s (learned)"; learned "$s"; done ;;
    generalisation) for s in "${gen_sections[@]}"; do echo "== $s"; planners "$s"; learned "$s"
        learned_ppo "$s"; learned_rl "$s"; learned_general "$s"; mappo_general "$s"; done ;;
    generalisation-ppo) for s in "${gen_sections[@]}"; do echo "== $s (PPO)"; learned_ppo "$s"; done ;;
    generalisation-rl) for s in "${gen_sections[@]}"; do echo "== $s (RL only)"; learned_rl "$s"; done ;;
    general) for s in paper "${gen_sections[@]}"; do echo "== $s (general)"; learned_general "$s"; done ;;
    mappo) for s in paper "${gen_sections[@]}"; do echo "== $s (mappo)"; mappo_general "$s"; done ;;
    pibt-order) stage_rows pibt-order ;;
    stage-*) stage_rows "${1#stage-}" ;;
    search) for s in "${search_sections[@]}" gen-movingai-warehouse-300-random-{2,3,4,5}; do
        echo "== $s (search)"; search "$s"; done ;;
    search-*) search "$1" ;;
    lifelong) for s in "${lifelong_sections[@]}"; do echo "== $s (lifelong)"; lifelong "$s"; done ;;
    lifelong-*) lifelong "$1" ;;
    pibt) for s in paper scale100-pibt movingai100 movingai300 "${gen_sections[@]}"; do
        echo "== $s (planners)"; planners "$s"; done ;;
    scale100-pibt) planners "$1" ;;
    pp) for s in paper scale100 movingai100 movingai300 "${gen_sections[@]}"; do
        echo "== $s (pp)"; prioritized "$s"; done ;;
    paper|scale100|cbs100|movingai100|movingai300|gen-*) planners "$1"; prioritized "$1"; learned "$1"; search "$1"
      learned_general "$1"; mappo_general "$1" ;;
    *) echo "unknown section '$1'" >&2; exit 2 ;;
  esac
}

sections=("$@")
[[ ${#sections[@]} -gt 0 ]] || sections=("${all_sections[@]}")
for s in "${sections[@]}"; do
  [[ $s == report ]] && continue
  echo "== $s"
  run_section "$s"
done

title() {
  case "$1" in
    paper) echo "40x40 warehouse, 30 robots (the paper's setting)" ;;
    scale100) echo "40x40 warehouse, 100 robots (the 30-robot policies, zero-shot)" ;;
    cbs100) echo "40x40 warehouse, 100 robots: CBS with the paper's 5-minute limit" ;;
    movingai100) echo "MovingAI warehouse-10-20-10-2-1, 100 robots (zero-shot)" ;;
    movingai300) echo "MovingAI warehouse-10-20-10-2-1, 300 robots (zero-shot)" ;;
    gen-warehouse40-aisle1-100) echo "Unseen: 40x40 warehouse, 1-wide aisles, 100 robots" ;;
    gen-rooms32-60) echo "Unseen: 32x32 rooms with doors, 60 robots" ;;
    gen-random32-100) echo "Unseen: MovingAI random-32-32-20, 100 robots" ;;
    gen-warehouse1300-195) echo "Unseen: 1,302-free-cell warehouse, 195 robots (15%), 128 steps" ;;
    gen-movingai-warehouse-300-random-*) echo "Unseen: MovingAI warehouse, 300 robots, random-${1##*-}.scen, 1000 steps" ;;
    search-warehouse40-100) echo "Search: 40x40 warehouse, 100 robots, stay rule" ;;
    search-warehouse40-100-standard) echo "Search: 40x40 warehouse, 100 robots, standard MAPF rule" ;;
    search-warehouse1300-195-standard) echo "Search: 1,302-free-cell warehouse, 195 robots (15%), 128 steps, standard MAPF rule (LaCAM* 10 s)" ;;
    search-movingai300-standard) echo "Search: MovingAI warehouse-10-20-10-2-1, 300 robots, standard MAPF rule" ;;
    search-movingai1000-standard) echo "Search: MovingAI warehouse-10-20-10-2-1, 1,000 robots, standard MAPF rule" ;;
    lifelong-warehouse1300-*) echo "Lifelong: 1,302-free-cell warehouse, goals on shelf faces, ${1##*-} robots, 256 steps" ;;
    lifelong-robot-runners-maze40) echo "Lifelong: Robot Runners maze example, 40 robots, 500 steps" ;;
    lifelong-robot-runners-warehouse2500) echo "Lifelong: Robot Runners warehouse example, 2,500 robots, 1,000 steps" ;;
  esac
}
args=()
for s in "${all_sections[@]}"; do
  # The smaller lifelong counts are rows of the sweep below, not tables.
  [[ $s == lifelong-warehouse1300-* && $s != lifelong-warehouse1300-192 ]] && continue
  files=()
  # On the unseen floors the plain "graphprox" rows are the general policy's;
  # the stages before it are labelled.
  stage=
  [[ $s == gen-* ]] && stage="#imitation"
  for f in results/$s.json results/$s-planners.json results/$s-pibt.json results/$s-pp.json \
    results/$s-learned.json \
    results/$s-lacam.json \
    results/$s-search.json; do
    [[ -f $f ]] || continue
    case "$f" in *-learned.json|*-search.json) files+=("$f$stage") ;; *) files+=("$f") ;; esac
  done
  [[ -f results/$s-ppo.json ]] && files+=("results/$s-ppo.json#imitation then PPO")
  [[ -f results/$s-rl.json ]] && files+=("results/$s-rl.json#RL only")
  if [[ -f results/$s-general.json ]]; then
    if [[ $s == gen-* ]]; then files+=("results/$s-general.json"); else files+=("results/$s-general.json#general policy"); fi
  fi
  if [[ -f results/$s-mappo.json ]]; then
    if [[ $s == gen-* ]]; then files+=("results/$s-mappo.json"); else files+=("results/$s-mappo.json#general policy"); fi
  fi
  [[ ${#files[@]} -gt 0 ]] && args+=(--section "$(title $s)=$(IFS=,; echo "${files[*]}")")
done
# Throughput against robots: one row per robot count.
sweep=()
for n in "${lifelong_robots[@]}"; do
  [[ -f results/lifelong-warehouse1300-$n.json ]] && sweep+=("results/lifelong-warehouse1300-$n.json")
done
[[ ${#sweep[@]} -gt 0 ]] && args+=(--sweep "Lifelong throughput against robots: 1,302-free-cell warehouse, goals on shelf faces=$(IFS=,; echo "${sweep[*]}")")
for p in "$pol"/*/; do
  [[ -f $p/summary.json ]] && args+=(--policy "$(basename "$p")=${p%/}")
done
$bin report "${args[@]}" --paper-targets "$(title paper)" --scale-targets "$(title scale100)" \
  --notes results/NOTES.md --out RESULTS.md
