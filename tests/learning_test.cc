// End-to-end learning, bounded by environment steps (not seconds): an
// in-process loop of RolloutWorker -> RolloutBatch -> PpoTrainer on a tiny
// open map must lift the success rate clearly above the random walk's within
// a fixed env-step budget. Prints the curve (success vs env steps).

#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>
#include <vector>

#include "actor/rollout_worker.h"
#include "learner/chunk_validator.h"
#include "learner/ppo_trainer.h"
#include "model/graphprox_net.h"
#include "model/torch_runtime.h"
#include "sim/random_walk.h"
#include "test_maps.h"

namespace gp {
namespace {

constexpr int kRobots = 3;
constexpr int kEnvs = 8;
constexpr int kChunkSteps = 24;
constexpr int kIterations = 40;  // budget: 40 * 8 * 24 = 7,680 env steps

std::shared_ptr<const GridMap> open_8x8() {
  return test::map_from_rows(std::vector<std::string>(8, "........"));
}

SimConfig sim_config() {
  SimConfig s;
  s.max_steps = 24;
  return s;
}

// Percent of robots on their goal at the end, random walk, same task source.
double random_walk_success(const std::shared_ptr<const GridMap>& map, int episodes) {
  RandomTaskSource tasks(map, kRobots, 99);
  WarehouseSim sim(map, sim_config(), kRobots, 0);
  Rng rng(5);
  Task task;
  std::vector<uint8_t> actions(kRobots);
  double arrived = 0;
  for (int e = 0; e < episodes; ++e) {
    tasks.make(static_cast<uint64_t>(e), task);
    sim.reset(task, static_cast<uint64_t>(e));
    while (!sim.over()) {
      random_walk_actions(sim, rng, actions.data());
      sim.step(actions.data());
    }
    arrived += sim.metrics().arrived;
  }
  return 100.0 * arrived / (episodes * kRobots);
}

TEST(Learning, PpoBeatsTheRandomWalkWithinAnEnvStepBudget) {
  configure_torch_runtime(1);
  const auto map = open_8x8();
  torch::manual_seed(1);
  GraphProxConfig mc;
  mc.layers = 1;
  mc.width = 8;
  mc.hidden = 32;
  mc.actor_radius = 1;
  const ActorCritic model = GraphProxNet(mc).ptr();

  RolloutOptions ro;
  ro.num_envs = kEnvs;
  ro.chunk_steps = kChunkSteps;
  ro.seed = 7;
  RolloutWorker worker(map, sim_config(), std::make_unique<RandomTaskSource>(map, kRobots, 7), ro);
  PpoConfig pc;
  pc.learning_rate = 2e-3;
  pc.epochs = 4;
  pc.minibatches = 2;
  PpoTrainer trainer(model, map, pc, 7);
  const ChunkValidator validator(*map, kRobots, kChunkSteps);

  const double random = random_walk_success(map, 400);
  std::vector<double> success;
  uint64_t version = 1;
  worker.set_policy(model, version);
  RolloutBatch batch(kRobots);
  std::printf("random walk: %.1f%% success\nenv_steps  success%%  episodes  entropy  approx_kl\n",
              random);
  for (int it = 0; it < kIterations; ++it) {
    batch.clear();
    double arrived = 0, robots = 0;
    for (const auto& c : worker.collect()) {
      ASSERT_FALSE(validator.check(c).has_value());
      ASSERT_EQ(c.policy_version(), version);
      for (const auto& end : c.episode_ends()) {
        arrived += end.metrics().arrived();
        robots += end.metrics().robots();
      }
      batch.add(c);
    }
    const PpoStats stats = trainer.update(batch);
    worker.set_policy(model, ++version);
    success.push_back(robots > 0 ? 100.0 * arrived / robots : 0.0);
    std::printf("%9llu  %8.1f  %8.0f  %7.3f  %9.5f\n",
                static_cast<unsigned long long>(worker.env_steps()), success.back(),
                robots / kRobots, stats.entropy, stats.approx_kl);
  }
  EXPECT_EQ(trainer.env_steps(), static_cast<uint64_t>(kIterations * kEnvs * kChunkSteps));
  const auto mean = [](auto first, auto last) {
    return std::accumulate(first, last, 0.0) / static_cast<double>(last - first);
  };
  const double start = mean(success.begin(), success.begin() + 3);
  const double end = mean(success.end() - 5, success.end());
  std::printf("start %.1f%%, end %.1f%% (random walk %.1f%%)\n", start, end, random);
  EXPECT_GT(end, random + 30.0);
  EXPECT_GT(end, start + 25.0);
}

}  // namespace
}  // namespace gp
