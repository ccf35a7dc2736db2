#pragma once
// Real rollouts for the trainer tests: a small 8x8 floor with 4 robots, a
// small GraphProx network, and chunks collected by a RolloutWorker.

#include <memory>
#include <vector>

#include "actor/rollout_worker.h"
#include "learner/rollout_batch.h"
#include "model/graphprox_net.h"
#include "test_maps.h"

namespace gp::test {

inline constexpr int kRolloutRobots = 4;

inline std::shared_ptr<const GridMap> rollout_map() {
  return map_from_rows({"........", "..@@....", "........", "....@@..", "........", "..@.....",
                        "........", "........"});
}

inline GraphProxConfig rollout_net_config() {
  GraphProxConfig c;
  c.layers = 2;
  c.width = 8;
  c.hidden = 16;
  c.actor_radius = 1;
  return c;
}

// `collects` collects of 4 envs x 16 steps by `model`, the RNGs seeded with `seed`.
inline std::vector<graphprox::proto::TrajectoryChunk> rollout_chunks(const ActorCritic& model,
                                                                     uint64_t seed,
                                                                     int collects = 2) {
  const auto map = rollout_map();
  SimConfig sim;
  sim.max_steps = 12;
  RolloutOptions o;
  o.num_envs = 4;
  o.chunk_steps = 16;
  o.seed = seed;
  RolloutWorker w(map, sim, std::make_unique<RandomTaskSource>(map, kRolloutRobots, seed), o);
  w.set_policy(model, 1);
  std::vector<graphprox::proto::TrajectoryChunk> chunks;
  for (int r = 0; r < collects; ++r) {
    for (const auto& c : w.collect()) chunks.push_back(c);
  }
  return chunks;
}

inline RolloutBatch batch_of(const std::vector<graphprox::proto::TrajectoryChunk>& chunks) {
  RolloutBatch b(kRolloutRobots);
  for (const auto& c : chunks) b.add(c);
  return b;
}

// A new network with `from`'s parameters and buffers.
inline ActorCritic copy_of(const ActorCritic& from) {
  ActorCritic to = GraphProxNet(rollout_net_config()).ptr();
  torch::NoGradGuard no_grad;
  const auto src = from->named_parameters();
  for (auto& p : to->named_parameters()) p.value().copy_(src[p.key()]);
  const auto src_buffers = from->named_buffers();
  for (auto& b : to->named_buffers()) b.value().copy_(src_buffers[b.key()]);
  return to;
}

}  // namespace gp::test
