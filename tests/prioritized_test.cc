// Prioritised planning under the stay rule: its plans pass the validator
// (under both goal rules) and never beat CBS's optimum; it orders arrivals
// in a dead-end corridor so the deeper goal is taken first; it reports a
// goal walled off by robots parked from the start as no solution, and an
// instance it cannot order as a time limit; on 1-wide-aisle warehouses with
// 100 robots it solves every instance, several only after a restart.

#include "planners/prioritized.h"

#include <gtest/gtest.h>

#include <string>

#include "planners/cbs.h"
#include "planners/plan_validator.h"
#include "test_maps.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using test::map_from_rows;
using test::task_of;

PlannerLimits limits(double seconds = 30, int max_steps = 500) {
  PlannerLimits l;
  l.time_limit_s = seconds;
  l.max_steps = max_steps;
  return l;
}

// Solves and checks the plan with the validator under both rules.
PlanResult solve(std::shared_ptr<const GridMap> m, const Task& t, double seconds = 30) {
  PrioritizedPlanner pp;
  PlanResult r = pp.solve(m, t, limits(seconds));
  if (r.solved) {
    for (const GoalRule rule : {GoalRule::kStay, GoalRule::kStandard}) {
      const PlanCheck check = validate_plan(*m, t, r.plan, true, rule);
      EXPECT_TRUE(check.ok) << to_string(rule) << ": " << check.error;
    }
  }
  return r;
}

int attempts(const PlanResult& r) { return std::stoi(r.message); }

TEST(PrioritizedTest, TheDeeperGoalOfADeadEndIsTakenFirst) {
  // A dead end going down from (0, 1). Robot 0's goal is at its mouth,
  // robot 1's at its far end; robot 0 starts next to the mouth, so it would
  // be there first and wall robot 1 off.
  const auto m = map_from_rows({"......", "......", ".@@@@@", ".@@@@@", ".@@@@@"});
  const Task t = task_of(*m, {{1, 1, 0, 2}, {5, 0, 0, 4}});
  const PlanResult r = solve(m, t);
  ASSERT_TRUE(r.solved) << r.message;
  // Robot 0 arrives only after robot 1 has gone past its goal.
  const int arrival0 = static_cast<int>(r.plan.paths[0].size()) - 1;
  int passed = -1;
  for (int time = 0; time < static_cast<int>(r.plan.paths[1].size()); ++time)
    if (r.plan.paths[1][time] == t.goals[0]) passed = time;
  EXPECT_GE(passed, 0);
  EXPECT_LT(passed, arrival0);
  EXPECT_EQ(r.plan.paths[0].back(), t.goals[0]);
  EXPECT_EQ(r.plan.paths[1].back(), t.goals[1]);
}

TEST(PrioritizedTest, PlansNeverBeatTheOptimumOfCbs) {
  const auto m = map_from_rows({"......", ".@..@.", "......", "..@@..", "......", ".@...."});
  int compared = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    RandomTaskSource tasks(m, 6, seed);
    Task t;
    tasks.make(0, t);
    CbsPlanner cbs;
    const PlanResult optimal = cbs.solve(m, t, limits(2));
    const PlanResult r = solve(m, t, 2);
    if (!optimal.solved || !r.solved) continue;
    ++compared;
    EXPECT_GE(r.plan.sum_of_costs(), optimal.plan.sum_of_costs()) << "seed " << seed;
  }
  EXPECT_GE(compared, 20);
}

TEST(PrioritizedTest, AGoalWalledOffByRobotsParkedFromTheStartIsNoSolution) {
  // Robot 0 starts on its goal in the middle of a corridor robot 1 must pass.
  const auto m = map_from_rows({"....."});
  const PlanResult walled = solve(m, task_of(*m, {{2, 0, 2, 0}, {0, 0, 4, 0}}));
  EXPECT_FALSE(walled.solved);
  EXPECT_FALSE(walled.timed_out);
  EXPECT_EQ(walled.message, "no solution: robots that start on their goals wall robot 1 off");
  // A goal in another component: refused before any search.
  const auto split = map_from_rows({"..@.."});
  const PlanResult apart = solve(split, task_of(*split, {{0, 0, 4, 0}}));
  EXPECT_FALSE(apart.solved);
  EXPECT_EQ(apart.message, "no solution: robot 0 cannot reach its goal");
}

TEST(PrioritizedTest, AnInstanceItCannotOrderEndsAtTheTimeLimit) {
  // Robot 0 stands in a dead end between its goal (towards the mouth) and
  // robot 1's (the far end): it can only get out across its own goal, where
  // it would be done. Under the stay rule nothing solves this; prioritised
  // planning keeps swapping the two robots' order until the limit.
  const auto m = map_from_rows({"....", ".@@@", ".@@@", ".@@@"});
  const PlanResult r = solve(m, task_of(*m, {{0, 2, 0, 1}, {3, 0, 0, 3}}), 0.2);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(r.message.rfind("time limit after ", 0), 0u) << r.message;
  EXPECT_GE(r.nodes_generated, 2);
  // With a bound on the attempts it gives up after them instead.
  PrioritizedPlanner bounded(0, 5);
  const PlanResult early = bounded.solve(m, task_of(*m, {{0, 2, 0, 1}, {3, 0, 0, 3}}), limits(30));
  EXPECT_FALSE(early.solved);
  EXPECT_FALSE(early.timed_out);
  EXPECT_EQ(early.nodes_generated, 5);
  EXPECT_EQ(early.message, "no plan in 5 attempts");
}

TEST(PrioritizedTest, SolvesOneWideAislesSomeOnlyAfterARestart) {
  WarehouseSpec spec;
  spec.aisle_width = 1;
  const auto m = std::make_shared<const GridMap>(generate_warehouse(spec));
  int restarted = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    RandomTaskSource tasks(m, 100, seed);
    Task t;
    tasks.make(0, t);
    const PlanResult r = solve(m, t);
    ASSERT_TRUE(r.solved) << "seed " << seed << ": " << r.message;
    restarted += attempts(r) > 1;
  }
  EXPECT_GE(restarted, 3) << "no instance needed the order changed";
}

}  // namespace
}  // namespace gp
