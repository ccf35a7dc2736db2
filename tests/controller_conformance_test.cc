// Every method the command line registers (cli/methods.h) through the same
// checks on a few small scenes: each chosen action is legal (on the map, onto
// a free cell), a fixed seed replays the same actions, methods that promise
// no collision cause none, the executed paths pass the plan validator, and a
// method that plans ahead brings every robot to its goal. A newly registered
// method is picked up here with no edit. Learned methods run a policy
// committed under policies/.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <vector>

#include "cli/methods.h"
#include "planners/plan_validator.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "util/input_error.h"
#include "warehouse/tasks.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

struct Scene {
  const char* name;
  std::vector<std::string> rows;
  int robots;
};

const Scene kScenes[] = {
    {"shelves", {"........", ".@@.@@..", "........", ".@@.@@..", "........"}, 4},
    {"open", {"......", "......", "......", "......", "......", "......"}, 6},
    {"corridor", {"@@.@@", ".....", "@@.@@"}, 2},
};

struct Rollout {
  std::vector<uint8_t> actions;  // robot-major per step
  Plan paths;                    // every robot's cell at every step
  Task task;
  EpisodeMetrics metrics;
  int64_t collisions = 0;
  bool timed_out = false;
};

std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  for (const MethodInfo& m : cli::cli_methods().methods()) names.push_back(m.name);
  return names;
}

class ControllerConformance : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    info_ = cli::cli_methods().find(GetParam());
    ASSERT_NE(info_, nullptr);
  }

  // A fresh controller of the method; learned methods get the first committed
  // policy they accept.
  std::unique_ptr<Controller> make() const {
    MethodRequest request;
    request.method = info_->name;
    request.options.limits.time_limit_s = 20.0;
    if (info_->policy_kind.empty()) return info_->make(request);
    std::vector<fs::path> policies;
    for (const auto& e : fs::directory_iterator(fs::path(GRAPHPROX_SOURCE_DIR) / "policies"))
      if (fs::exists(e.path() / "policy.pt")) policies.push_back(e.path() / "policy.pt");
    std::sort(policies.begin(), policies.end());
    for (const fs::path& p : policies) {
      request.policy_path = p.string();
      try {
        return info_->make(request);
      } catch (const InputError&) {
        // another kind, or a build without LibTorch
      }
    }
    return nullptr;
  }

  Rollout run(Controller& c, const Scene& scene, uint64_t seed) const {
    const auto map = test::map_from_rows(scene.rows);
    SimConfig config;
    config.max_steps = 40;
    WarehouseSim sim(map, config, scene.robots, seed);
    Rollout r;
    RandomTaskSource(map, scene.robots, seed).make(0, r.task);
    sim.reset(r.task);
    c.begin_episode(sim, seed);
    const int n = scene.robots;
    r.paths.paths.resize(n);
    std::vector<uint8_t> actions(n), mask(n * kNumActions);
    for (;;) {
      for (int i = 0; i < n; ++i) r.paths.paths[i].push_back(sim.positions()[i]);
      if (sim.over()) break;
      sim.action_mask(mask.data());
      c.act(sim, actions.data());
      for (int i = 0; i < n; ++i) {
        EXPECT_LT(actions[i], kNumActions) << "robot " << i << " at t=" << sim.t();
        EXPECT_TRUE(actions[i] < kNumActions && mask[i * kNumActions + actions[i]])
            << "robot " << i << " at t=" << sim.t() << " chose illegal action " << int(actions[i]);
      }
      r.actions.insert(r.actions.end(), actions.begin(), actions.end());
      sim.step(actions.data());
      r.collisions += sim.last_step_collisions();
    }
    r.metrics = sim.metrics();
    r.timed_out = c.timed_out();
    return r;
  }

  const MethodInfo* info_ = nullptr;
};

TEST_P(ControllerConformance, DescribesItself) {
  EXPECT_FALSE(info_->description.empty());
  EXPECT_TRUE(info_->make);
}

TEST_P(ControllerConformance, PassesTheChecksOnEveryScene) {
  std::unique_ptr<Controller> controller = make();
  if (!controller) {
#ifdef GRAPHPROX_WITH_TORCH
    FAIL() << "no committed policy of kind " << info_->policy_kind << " under policies";
#else
    GTEST_SKIP() << info_->name << " needs LibTorch";
#endif
  }
  EXPECT_EQ(controller->name(), info_->name);
  for (const Scene& scene : kScenes) {
    SCOPED_TRACE(scene.name);
    for (uint64_t seed : {1u, 7u}) {
      SCOPED_TRACE("seed " + std::to_string(seed));
      const Rollout a = run(*controller, scene, seed);
      EXPECT_EQ(a.metrics.illegal_actions, 0);
      // The same seed again, on this controller and on a fresh one.
      EXPECT_EQ(run(*controller, scene, seed).actions, a.actions);
      EXPECT_EQ(run(*make(), scene, seed).actions, a.actions);
      if (info_->collision_free) {
        EXPECT_EQ(a.collisions, 0);
        EXPECT_EQ(a.metrics.collisions(), 0);
      }
      const auto map = test::map_from_rows(scene.rows);
      const PlanCheck executed = validate_plan(*map, a.task, a.paths, /*require_goals=*/false);
      EXPECT_TRUE(executed.ok) << executed.error;
      if (info_->plans_ahead && !a.timed_out) {
        EXPECT_TRUE(a.metrics.all_arrived());
        Plan to_goals = a.paths;
        for (int i = 0; i < to_goals.num_robots(); ++i) {
          auto& path = to_goals.paths[i];
          const auto arrival = std::find(path.begin(), path.end(), a.task.goals[i]);
          if (arrival != path.end()) path.erase(arrival + 1, path.end());
        }
        const PlanCheck solved = validate_plan(*map, a.task, to_goals);
        EXPECT_TRUE(solved.ok) << solved.error;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, ControllerConformance, ::testing::ValuesIn(registered_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string name = p.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace gp
