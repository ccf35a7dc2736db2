// LaCAM under both goal rules: its plans pass the validator; it solves
// every small instance CBS solves, also ones where one PIBT roll-out fails;
// it reports an unsolvable instance as such instead of timing out; a robot
// resting on its goal may step aside under the standard rule and never
// under the stay rule; it solves a 40x40 warehouse with 100 robots, where
// CBS solves none.

#include "planners/lacam.h"

#include <gtest/gtest.h>

#include "planners/cbs.h"
#include "planners/pibt.h"
#include "planners/plan_validator.h"
#include "test_maps.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using test::map_from_rows;
using test::task_of;

PlannerLimits limits(GoalRule rule = GoalRule::kStay, double seconds = 30) {
  PlannerLimits l;
  l.time_limit_s = seconds;
  l.max_steps = 2000;
  l.goal_rule = rule;
  return l;
}

// Solves and checks the plan with the validator.
PlanResult solve(std::shared_ptr<const GridMap> m, const Task& t, uint64_t seed = 0,
                 GoalRule rule = GoalRule::kStay) {
  LacamPlanner lacam(seed);
  PlanResult r = lacam.solve(m, t, limits(rule));
  if (r.solved) {
    const PlanCheck check = validate_plan(*m, t, r.plan, true, rule);
    EXPECT_TRUE(check.ok) << check.error;
  }
  return r;
}

constexpr GoalRule kRules[] = {GoalRule::kStay, GoalRule::kStandard};

TEST(LacamTest, TwoRobotsPassEachOtherThroughASidePocket) {
  // A corridor with one pocket: the robots must use it to swap ends.
  const auto m = map_from_rows({".......", "@@@.@@@"});
  const Task t = task_of(*m, {{0, 0, 6, 0}, {6, 0, 0, 0}});
  for (const GoalRule rule : kRules) {
    const PlanResult r = solve(m, t, 0, rule);
    ASSERT_TRUE(r.solved) << to_string(rule) << ": " << r.message;
    EXPECT_EQ(r.plan.at(0, r.plan.makespan()), t.goals[0]);
    EXPECT_EQ(r.plan.at(1, r.plan.makespan()), t.goals[1]);
  }
}

TEST(LacamTest, AnUnsolvableInstanceIsReportedAsSuch) {
  // Two robots that must swap in a corridor without a passing place.
  const auto m = map_from_rows({"....."});
  const Task t = task_of(*m, {{0, 0, 4, 0}, {4, 0, 0, 0}});
  for (const GoalRule rule : kRules) {
    const PlanResult r = solve(m, t, 0, rule);
    EXPECT_FALSE(r.solved) << to_string(rule);
    EXPECT_FALSE(r.timed_out) << to_string(rule);
    EXPECT_EQ(r.message.rfind("no solution", 0), 0u) << to_string(rule) << ": " << r.message;
  }
  // A goal in another component: refused before any search.
  const auto split = map_from_rows({"..@.."});
  const PlanResult apart = solve(split, task_of(*split, {{0, 0, 4, 0}}));
  EXPECT_FALSE(apart.solved);
  EXPECT_EQ(apart.message.rfind("no solution", 0), 0u) << apart.message;
}

TEST(LacamTest, ARobotOnItsGoalStepsAsideOnlyUnderTheStandardRule) {
  // Robot 1 starts on its goal above the only pocket; robot 0 must pass it.
  const auto m = map_from_rows({".....", "@@.@@"});
  const Task t = task_of(*m, {{0, 0, 4, 0}, {2, 0, 2, 0}});
  const PlanResult stay = solve(m, t, 0, GoalRule::kStay);
  EXPECT_FALSE(stay.solved);
  EXPECT_EQ(stay.message.rfind("no solution", 0), 0u) << stay.message;
  const PlanResult standard = solve(m, t, 0, GoalRule::kStandard);
  ASSERT_TRUE(standard.solved) << standard.message;
  // Robot 1 left its goal and came back: its cost is its last arrival.
  EXPECT_GT(standard.plan.paths[1].size(), 1u);
  EXPECT_EQ(standard.plan.paths[1].back(), t.goals[1]);
  EXPECT_FALSE(validate_plan(*m, t, standard.plan, true, GoalRule::kStay).ok);
}

// Dense random instances on a small floor with obstacles: every one CBS
// solves (under the stay rule, so solvable under both), LaCAM solves, and
// among them are some where one PIBT roll-out fails (PIBT is incomplete;
// LaCAM is not). Under the stay rule LaCAM's search is far slower (the
// generator's arrivals are for good): 10 robots here can take it minutes.
// Returns how many of them one PIBT roll-out failed.
int solves_what_cbs_solves(int robots, GoalRule rule) {
  const auto m = map_from_rows({"......", ".@..@.", "......", "..@@..", "......", ".@...."});
  int cbs_solved = 0, pibt_failed = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    RandomTaskSource tasks(m, robots, seed);
    Task t;
    tasks.make(0, t);
    CbsPlanner cbs;
    const PlanResult optimal = cbs.solve(m, t, limits(GoalRule::kStay, 2));
    if (!optimal.solved) continue;
    ++cbs_solved;
    const PlanResult r = solve(m, t, seed, rule);
    EXPECT_TRUE(r.solved) << robots << " robots, seed " << seed << ", " << to_string(rule) << ": "
                          << r.message;
    // CBS's optimum is under the stay rule; only there is it a bound.
    if (r.solved && rule == GoalRule::kStay) {
      EXPECT_GE(r.plan.sum_of_costs(), optimal.plan.sum_of_costs()) << "seed " << seed;
    }
    PibtPlanner pibt(seed, 1);
    if (!pibt.solve(m, t, limits()).solved) ++pibt_failed;
  }
  EXPECT_GE(cbs_solved, 15);
  return pibt_failed;
}

TEST(LacamTest, SolvesEverySmallInstanceCbsSolvesIncludingOnesWherePibtFails) {
  EXPECT_GE(solves_what_cbs_solves(10, GoalRule::kStandard), 1)
      << "no instance where a single PIBT roll-out fails";
  solves_what_cbs_solves(7, GoalRule::kStay);
}

// LaCAM*: given time, its plans' sum of costs comes down to CBS's optimum
// (stay rule, where CBS is optimal), below plain LaCAM's first plan. The
// searches run until they are exhausted (the time limits are only a bound).
TEST(LacamTest, TheAnytimeRefinementReachesCbsOptimalSumOfCosts) {
  const auto m = map_from_rows({"......", ".@..@.", "......", "..@@..", "......", ".@...."});
  int improved = 0, instances = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    RandomTaskSource tasks(m, 5, seed);
    Task t;
    tasks.make(0, t);
    const PlanResult optimal = CbsPlanner().solve(m, t, limits(GoalRule::kStay, 300));
    if (!optimal.solved) continue;
    ++instances;
    const PlanResult first = solve(m, t, seed);
    PlanResult refined =
        LacamPlanner(seed, /*anytime=*/true).solve(m, t, limits(GoalRule::kStay, 300));
    ASSERT_TRUE(refined.solved) << "seed " << seed << ": " << refined.message;
    EXPECT_NE(refined.message.find("optimal: search exhausted"), std::string::npos)
        << "seed " << seed << ": " << refined.message;
    EXPECT_TRUE(validate_plan(*m, t, refined.plan).ok) << "seed " << seed;
    EXPECT_EQ(refined.plan.sum_of_costs(), optimal.plan.sum_of_costs())
        << "seed " << seed << ": " << refined.message;
    EXPECT_LE(refined.plan.sum_of_costs(), first.plan.sum_of_costs()) << "seed " << seed;
    improved += refined.plan.sum_of_costs() < first.plan.sum_of_costs();
  }
  EXPECT_GE(instances, 8);
  EXPECT_GE(improved, 1) << "plain LaCAM was already optimal on every instance";
}

TEST(LacamTest, SolvesTheFortyByFortyWarehouseWithOneHundredRobots) {
  const auto m = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    RandomTaskSource tasks(m, 100, seed);
    Task t;
    tasks.make(0, t);
    for (const GoalRule rule : kRules) {
      const PlanResult r = solve(m, t, seed, rule);
      ASSERT_TRUE(r.solved) << "seed " << seed << ", " << to_string(rule) << ": " << r.message;
      // Under the standard rule, within the paper's 500 steps.
      if (rule == GoalRule::kStandard) {
        EXPECT_LE(r.plan.makespan(), 500) << "seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace gp
