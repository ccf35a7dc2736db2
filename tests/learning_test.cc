// End-to-end learning, bounded by environment steps (not seconds): an
// in-process loop of RolloutWorker -> RolloutBatch -> PpoTrainer must lift the
// success rate within a fixed env-step budget - clearly above the random walk
// on a small open map, and to >= 95% for one robot in a corridor and for two
// robots that must pass each other. Prints each curve (success vs env steps).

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

constexpr int kEnvs = 8;

SimConfig sim_config(int max_steps) {
  SimConfig s;
  s.max_steps = max_steps;
  return s;
}

// Percent of robots on their goal at the end, random walk, same kind of tasks.
double random_walk_success(const std::shared_ptr<const GridMap>& map, TaskSource& tasks,
                           int max_steps, int episodes) {
  const int robots = tasks.num_robots();
  WarehouseSim sim(map, sim_config(max_steps), robots, 0);
  Rng rng(5);
  Task task;
  std::vector<uint8_t> actions(static_cast<size_t>(robots));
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
  return 100.0 * arrived / (episodes * robots);
}

struct Problem {
  std::shared_ptr<const GridMap> map;
  std::unique_ptr<TaskSource> tasks;
  int max_steps = 24;
  int iterations = 40;  // PPO updates; budget = iterations * kEnvs * max_steps env steps
  float progress_reward = 0.0f;
  double entropy_coef = PpoConfig{}.entropy_coef;
  GraphProxConfig model = small_model();

  static GraphProxConfig small_model() {
    GraphProxConfig mc;
    mc.layers = 1;
    mc.width = 8;
    mc.hidden = 32;
    mc.actor_radius = 1;
    return mc;
  }
};

// Two robots start at two cells with their goals swapped; which of the two
// robot 0 starts at alternates by episode.
class SwapEndsTasks final : public TaskSource {
 public:
  SwapEndsTasks(int left, int right) : left_(left), right_(right) {}
  int num_robots() const override { return 2; }
  void make(uint64_t episode, Task& out) override {
    const bool flip = episode % 2 == 1;
    out.starts = {flip ? right_ : left_, flip ? left_ : right_};
    out.goals = {out.starts[1], out.starts[0]};
  }
  std::string describe() const override { return "swap ends"; }
  std::unique_ptr<TaskSource> clone() const override {
    return std::make_unique<SwapEndsTasks>(*this);
  }

 private:
  int left_, right_;
};

// RolloutWorker -> RolloutBatch -> PpoTrainer in one process; the success
// rate of the episodes each iteration finished, printed as a curve.
std::vector<double> learning_curve(Problem& p, uint64_t seed) {
  configure_torch_runtime(1);
  const int robots = p.tasks->num_robots();
  torch::manual_seed(seed);
  const ActorCritic model = GraphProxNet(p.model).ptr();
  SimConfig sim = sim_config(p.max_steps);
  sim.reward.progress = p.progress_reward;

  RolloutOptions ro;
  ro.num_envs = kEnvs;
  ro.chunk_steps = p.max_steps;
  ro.seed = seed;
  ro.model_hash = 0x5eed;
  RolloutWorker worker(p.map, sim, p.tasks->clone(), ro);
  PpoConfig pc;
  pc.learning_rate = 2e-3;
  pc.epochs = 4;
  pc.minibatches = 2;
  pc.entropy_coef = p.entropy_coef;
  PpoTrainer trainer(model, p.map, pc, seed);
  const ChunkValidator validator(*p.map, ro.model_hash, robots, p.max_steps);

  std::vector<double> success;
  uint64_t version = 1;
  worker.set_policy(model, version);
  RolloutBatch batch(robots);
  std::printf("env_steps  success%%  episodes  entropy  approx_kl\n");
  for (int it = 0; it < p.iterations; ++it) {
    batch.clear();
    double arrived = 0, total = 0;
    for (const auto& c : worker.collect()) {
      EXPECT_FALSE(validator.check(c).has_value());
      EXPECT_EQ(c.policy_version(), version);
      for (const auto& end : c.episode_ends()) {
        arrived += end.metrics().arrived();
        total += end.metrics().robots();
      }
      batch.add(c);
    }
    const PpoStats stats = trainer.update(batch);
    worker.set_policy(model, ++version);
    success.push_back(total > 0 ? 100.0 * arrived / total : 0.0);
    std::printf("%9llu  %8.1f  %8.0f  %7.3f  %9.5f\n",
                static_cast<unsigned long long>(worker.env_steps()), success.back(), total / robots,
                stats.entropy, stats.approx_kl);
  }
  EXPECT_EQ(trainer.env_steps(), static_cast<uint64_t>(p.iterations * kEnvs * p.max_steps));
  return success;
}

double mean(std::vector<double>::const_iterator first, std::vector<double>::const_iterator last) {
  return std::accumulate(first, last, 0.0) / static_cast<double>(last - first);
}

TEST(Learning, PpoBeatsTheRandomWalkWithinAnEnvStepBudget) {
  Problem p{test::map_from_rows(std::vector<std::string>(8, "........")), nullptr, 24, 40};
  p.tasks = std::make_unique<RandomTaskSource>(p.map, 3, 7);  // 7,680 env steps
  RandomTaskSource walk_tasks(p.map, 3, 99);
  const double random = random_walk_success(p.map, walk_tasks, p.max_steps, 400);
  const std::vector<double> success = learning_curve(p, 7);
  const double start = mean(success.begin(), success.begin() + 3);
  const double end = mean(success.end() - 5, success.end());
  std::printf("start %.1f%%, end %.1f%% (random walk %.1f%%)\n", start, end, random);
  EXPECT_GT(end, random + 30.0);
  EXPECT_GT(end, start + 25.0);
}

TEST(Learning, OneRobotFindsItsGoalInACorridor) {
  Problem p{test::map_from_rows({"............"}), nullptr, 24, 30};
  p.tasks = std::make_unique<RandomTaskSource>(p.map, 1, 3);  // 5,760 env steps
  const std::vector<double> success = learning_curve(p, 3);
  const double end = mean(success.end() - 5, success.end());
  std::printf("corridor: end %.1f%%\n", end);
  EXPECT_GE(end, 95.0);
}

TEST(Learning, TwoRobotsLearnToPassEachOther) {
  // The robots swap the two ends of the middle row; the pillar blocks the
  // straight line, so each must leave the row and they must not meet head-on.
  Problem p{test::map_from_rows({".......", "...@...", "......."}), nullptr, 24, 60};
  p.tasks = std::make_unique<SwapEndsTasks>(p.map->node_at(0, 1), p.map->node_at(6, 1));
  p.progress_reward = 0.1f;
  p.model.layers = 2;
  p.model.actor_radius = 2;
  const std::vector<double> success = learning_curve(p, 11);  // 11,520 env steps
  const double end = mean(success.end() - 5, success.end());
  std::printf("pass: end %.1f%%\n", end);
  EXPECT_GE(end, 95.0);
}

}  // namespace
}  // namespace gp
