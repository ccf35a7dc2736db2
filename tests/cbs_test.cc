#include "planners/cbs.h"

#include <gtest/gtest.h>

#include "joint_search.h"
#include "planners/distance_table.h"
#include "planners/pibt.h"
#include "planners/plan_validator.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "util/rng.h"
#include "warehouse/movingai.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using test::task_of;

PlanResult solve(std::shared_ptr<const GridMap> m, const Task& t, double limit = 30) {
  PlannerLimits limits;
  limits.time_limit_s = limit;
  CbsPlanner cbs;
  PlanResult r = cbs.solve(m, t, limits);
  if (r.solved) {
    const PlanCheck check = validate_plan(*m, t, r.plan);
    EXPECT_TRUE(check.ok) << check.error;
  }
  return r;
}

// Runs the plan in the simulator: every robot must arrive, with no collision.
void expect_executes_cleanly(std::shared_ptr<const GridMap> m, const Task& t, const Plan& plan) {
  SimConfig cfg;
  cfg.max_steps = std::max(1, plan.makespan() + 1);
  WarehouseSim sim(m, cfg, t.num_robots(), 0);
  sim.reset(t);
  std::vector<uint8_t> actions(t.num_robots());
  for (int step = 0; !sim.over(); ++step) {
    for (int i = 0; i < t.num_robots(); ++i) {
      actions[i] = static_cast<uint8_t>(action_between(*m, plan.at(i, step), plan.at(i, step + 1)));
    }
    sim.step(actions.data());
  }
  EXPECT_EQ(sim.metrics().collisions(), 0);
  EXPECT_TRUE(sim.metrics().all_arrived());
  EXPECT_EQ(sim.metrics().sum_of_costs, plan.sum_of_costs());
}

TEST(Cbs, KnownOptimalCosts) {
  struct Case {
    const char* name;
    std::vector<std::string> rows;
    std::vector<std::array<int, 4>> robots;
    long optimal;
  };
  const std::vector<Case> cases = {
      // Independent robots: each its shortest path.
      {"independent", {".....", "....."}, {{0, 0, 4, 0}, {0, 1, 4, 1}}, 8},
      // Head-on in a corridor with one siding: one robot steps into the
      // siding and out again (4 + 2), the other waits one step for the
      // siding to be reached (4 + 1).
      {"siding", {".....", "@@.@@"}, {{0, 0, 4, 0}, {4, 0, 0, 0}}, 11},
      // Crossing at a junction: one of them waits one step.
      {"crossing", {"@.@", "...", "@.@"}, {{0, 1, 2, 1}, {1, 0, 1, 2}}, 5},
      // A robot whose goal lies in the other's way must arrive after it passes.
      {"goal in the way", {"....."}, {{0, 0, 4, 0}, {1, 0, 2, 0}}, -1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto m = test::map_from_rows(c.rows);
    const Task t = task_of(*m, c.robots);
    const long brute = test::joint_optimal_soc(*m, t);
    if (c.optimal >= 0) {
      EXPECT_EQ(brute, c.optimal) << "hand-computed optimum";
    }
    const PlanResult r = solve(m, t, brute < 0 ? 0.5 : 30);
    if (brute < 0) {
      EXPECT_FALSE(r.solved);
      continue;
    }
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_EQ(r.plan.sum_of_costs(), brute);
    expect_executes_cleanly(m, t, r.plan);
  }
}

TEST(Cbs, EqualsBruteForceOnRandomSmallInstances) {
  const std::vector<std::vector<std::string>> maps = {
      {"....", "....", "...."},
      {"..@..", ".....", "@.@.@", "....."},
      {"......", "@@.@@.", "......"},
      {"...", ".@.", "..."},
  };
  Rng rng(42);
  int solved = 0;
  for (int trial = 0; trial < 60; ++trial) {
    auto m = test::map_from_rows(maps[trial % maps.size()]);
    const int robots = 1 + trial % 3;
    RandomTaskSource src(m, robots, 1000 + trial);
    Task t;
    src.make(0, t);
    const long brute = test::joint_optimal_soc(*m, t);
    SCOPED_TRACE("trial " + std::to_string(trial));
    // CBS cannot prove an instance unsolvable; it must just never claim a plan.
    const PlanResult r = solve(m, t, brute < 0 ? 0.2 : 30);
    if (brute < 0) {
      EXPECT_FALSE(r.solved);
      continue;
    }
    ASSERT_TRUE(r.solved) << r.message;
    EXPECT_EQ(r.plan.sum_of_costs(), brute);
    expect_executes_cleanly(m, t, r.plan);
    ++solved;
  }
  EXPECT_GT(solved, 40);
}

TEST(Cbs, SolvesA40x40WarehouseWith20Robots) {
  auto m = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  RandomTaskSource src(m, 20, 3);
  Task t;
  src.make(0, t);
  const PlanResult r = solve(m, t, 60);
  ASSERT_TRUE(r.solved) << r.message;
  expect_executes_cleanly(m, t, r.plan);
}

TEST(Cbs, NeverWorseThanPibtsSumOfCosts) {
  auto m = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  for (int robots : {10, 25, 40}) {
    RandomTaskSource src(m, robots, 77);
    for (uint64_t e = 0; e < 3; ++e) {
      Task t;
      src.make(e, t);
      SCOPED_TRACE(std::to_string(robots) + " robots, task " + std::to_string(e));
      const PlanResult pibt = PibtPlanner(e).solve(m, t, PlannerLimits{});
      ASSERT_TRUE(pibt.solved) << pibt.message;
      ASSERT_TRUE(validate_plan(*m, t, pibt.plan).ok);
      const PlanResult cbs = solve(m, t, 60);
      ASSERT_TRUE(cbs.solved) << cbs.message;
      EXPECT_LE(cbs.plan.sum_of_costs(), pibt.plan.sum_of_costs());
      // And no better than every robot alone on its shortest path.
      int64_t lower = 0;
      for (int i = 0; i < robots; ++i) lower += bfs_distances(*m, t.goals[i])[t.starts[i]];
      EXPECT_GE(cbs.plan.sum_of_costs(), lower);
    }
  }
}

TEST(Cbs, StopsAtItsTimeLimitOnAHardInstanceAndSaysSo) {
  // 60 robots on a 1-wide 20x20 warehouse: far beyond optimal search in 1 s.
  WarehouseSpec spec;
  spec.width = spec.height = 20;
  spec.aisle_width = spec.cross_aisle_width = spec.border_width = 1;
  spec.shelf_depth = 1;
  auto m = std::make_shared<const GridMap>(generate_warehouse(spec));
  RandomTaskSource src(m, 60, 1);
  Task t;
  src.make(0, t);
  const PlanResult r = solve(m, t, 1.0);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.timed_out);
  EXPECT_NE(r.message.find("time limit"), std::string::npos) << r.message;
}

TEST(Cbs, NodeBudgetEndsTheSearchAsAFailure) {
  WarehouseSpec spec;
  spec.width = spec.height = 20;
  spec.aisle_width = spec.cross_aisle_width = spec.border_width = 1;
  spec.shelf_depth = 1;
  auto m = std::make_shared<const GridMap>(generate_warehouse(spec));
  RandomTaskSource src(m, 60, 1);
  Task t;
  src.make(0, t);
  PlannerLimits limits;
  limits.max_nodes = 50;
  const PlanResult r = CbsPlanner().solve(m, t, limits);
  EXPECT_FALSE(r.solved);
  EXPECT_FALSE(r.timed_out);
  EXPECT_NE(r.message.find("budget"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace gp
