#include "sim/vec_sim.h"

#include <gtest/gtest.h>

#include "sim/random_walk.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

std::shared_ptr<const GridMap> floor20() {
  WarehouseSpec s;
  s.width = s.height = 20;
  return std::make_shared<const GridMap>(generate_warehouse(s));
}

// Runs `steps` random-walk steps; returns every position and reward seen.
std::vector<int64_t> run(uint64_t seed, int steps,
                         std::vector<EpisodeMetrics>* finished = nullptr) {
  auto map = floor20();
  SimConfig cfg;
  cfg.max_steps = 40;
  VecSim sims(map, cfg, std::make_unique<RandomTaskSource>(map, 12, seed), 4, seed);
  sims.reset();
  Rng rng(seed);
  std::vector<uint8_t> actions(4 * 12);
  std::vector<int64_t> trace;
  for (int s = 0; s < steps; ++s) {
    for (int k = 0; k < 4; ++k) random_walk_actions(sims.env(k), rng, actions.data() + 12 * k);
    sims.step(actions.data());
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < 12; ++i) {
        trace.push_back(sims.env(k).positions()[i]);
        trace.push_back(static_cast<int64_t>(sims.env(k).rewards()[i] * 1000));
      }
    }
    if (finished) finished->insert(finished->end(), sims.finished().begin(), sims.finished().end());
  }
  return trace;
}

TEST(VecSim, DeterministicFromItsSeed) {
  EXPECT_EQ(run(3, 150), run(3, 150));
  EXPECT_NE(run(3, 150), run(4, 150));
}

TEST(VecSim, AutoResetReportsEveryEpisodeOnceWithDistinctTaskIndices) {
  std::vector<EpisodeMetrics> finished;
  run(5, 200, &finished);  // 40-step limit: each env finishes 5 episodes
  ASSERT_EQ(finished.size(), 20u);
  std::set<uint64_t> episodes;
  for (const auto& m : finished) {
    EXPECT_TRUE(episodes.insert(m.episode).second);
    EXPECT_LE(m.steps, 40);
    EXPECT_EQ(m.robots, 12);
  }
}

TEST(VecSim, WithoutAutoResetFinishedEnvsWaitForReset) {
  auto map = floor20();
  SimConfig cfg;
  cfg.max_steps = 5;
  VecSim sims(map, cfg, std::make_unique<RandomTaskSource>(map, 3, 1), 2, 1, /*auto_reset=*/false);
  sims.reset();
  std::vector<uint8_t> waits(2 * 3, kWait);
  for (int s = 0; s < 5; ++s) sims.step(waits.data());
  EXPECT_TRUE(sims.env(0).over());
  EXPECT_EQ(sims.ended()[0], 1);
  EXPECT_EQ(sims.finished().size(), 2u);
  sims.step(waits.data());  // over environments are skipped
  EXPECT_TRUE(sims.finished().empty());
  EXPECT_EQ(sims.ended()[0], 0);
  sims.reset_env(1);
  EXPECT_FALSE(sims.env(1).over());
  EXPECT_TRUE(sims.env(0).over());
}

TEST(VecSim, ActionMasksAreEnvironmentMajor) {
  auto map = floor20();
  VecSim sims(map, SimConfig{}, std::make_unique<RandomTaskSource>(map, 5, 2), 3, 2);
  sims.reset();
  std::vector<uint8_t> all(3 * 5 * kNumActions), one(5 * kNumActions);
  sims.action_masks(all.data());
  for (int k = 0; k < 3; ++k) {
    sims.env(k).action_mask(one.data());
    EXPECT_TRUE(std::equal(one.begin(), one.end(), all.begin() + k * 5 * kNumActions));
  }
}

}  // namespace
}  // namespace gp
