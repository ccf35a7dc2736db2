#!/usr/bin/env bash
# A method on the MovingAI warehouse with 300 robots (random-2...5.scen) over
# seeds no result uses, for changes to PIBT and the methods built on it:
# `graphprox eval --seed 7k --episodes 5` for k = 1...K on each file, then the
# means of success, episodes with every robot home, and sum of costs.
#
#   bash deploy/seed_sweep.sh pibt 10              # 200 episodes, about a minute
#   bash deploy/seed_sweep.sh graphprox+pibt 4     # 80 episodes
#   GRAPHPROX_BIN=/tmp/old/graphprox bash deploy/seed_sweep.sh pibt 10   # another build
#
# The results' own seeds for these files are 182...185 (configs/generalisation/),
# outside 7, 14, ..., 7K for K up to 25.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
method=${1:?usage: seed_sweep.sh METHOD [K]}
k_max=${2:-10}
bin=${GRAPHPROX_BIN:-build/bin/graphprox}
[[ -x $bin ]] || { echo "build first: $bin not found" >&2; exit 1; }
[[ $k_max =~ ^[1-9][0-9]*$ ]] || { echo "K must be a positive whole number, got '$k_max'" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "file seed success% all-home% sum-of-costs"
for s in 2 3 4 5; do
  for k in $(seq 1 "$k_max"); do
    json="$out/$s-$k.json"
    "$bin" eval --method "$method" --config "configs/generalisation/movingai-warehouse-300-random-$s.textproto" \
      --seed $((7 * k)) --episodes 5 --log-level warn --json "$json" >/dev/null
    /usr/bin/python3 - "$json" "$method" "random-$s" $((7 * k)) <<'EOF'
import json, sys
m = json.load(open(sys.argv[1]))["methods"][sys.argv[2]]
print(sys.argv[3], sys.argv[4], round(m["success_rate"]["mean"], 2), m["all_success_rate"]["mean"],
      round(m["sum_of_costs"]["mean"]))
EOF
  done
done | tee "$out/rows.txt"
awk '{s += $3; a += $4; c += $5; n++}
  END {printf "mean over %d points (%d episodes): success %.2f%%, every robot home %.2f%%, sum of costs %.0f\n",
       n, 5 * n, s / n, a / n, c / n}' "$out/rows.txt"
