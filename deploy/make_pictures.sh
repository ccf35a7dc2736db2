#!/usr/bin/env bash
# The README's pictures, made by the commands they illustrate from committed
# inputs (policies in policies/, configs, the MovingAI files in
# data/mapf-benchmark/), into docs/images/. Run from anywhere after deploy/setup.sh:
#   bash deploy/make_pictures.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=${GRAPHPROX_BIN:-build/bin/graphprox}
out=docs/images
pol=policies
mkdir -p "$out"
set -x

# The paper's setting: the committed GraphProx policy (stage 2), sampled as
# RESULTS.md evaluates it, on episode 0 of seed 1.
"$bin" render --method graphprox --policy "$pol/warehouse40-30-graphprox-parked/policy.pt" \
  --policy-mode sample --config configs/warehouse40-30.textproto --seed 1 \
  --out "$out/episode-warehouse40-30-graphprox.svg"

# 300 robots on MovingAI's 161x63 warehouse: PIBT, and the same policy
# zero-shot (a still of step 400, where it jams).
"$bin" render --method pibt --config configs/movingai-warehouse-300.textproto --seed 1 \
  --step-seconds 0.1 --out "$out/episode-movingai-300-pibt.svg"
"$bin" render --method graphprox --policy "$pol/warehouse40-30-graphprox-parked/policy.pt" \
  --policy-mode sample --config configs/movingai-warehouse-300.textproto --seed 1 --frame 400 \
  --out "$out/still-movingai-300-graphprox.svg"

# Learning curves of the two networks' first stage, from their packages.
"$bin" plot graphprox="$pol/warehouse40-30-graphprox" mappo="$pol/warehouse40-30-mappo" \
  --out "$out/learning-curves-warehouse40-30.svg"
