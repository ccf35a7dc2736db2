// The plan refiner and the scatter paths LaCAM's generator follows: refined
// plans stay valid under both goal rules and never cost more; a needless
// detour and needless waits are removed; under the stay rule no re-planned
// path touches its goal before its end. Scatter paths run from start to goal
// within their margin, and meet each other less than shortest paths do.

#include "planners/plan_refiner.h"

#include <gtest/gtest.h>

#include "planners/distance_table.h"
#include "planners/lacam.h"
#include "planners/plan_validator.h"
#include "planners/scatter_paths.h"
#include "test_maps.h"
#include "warehouse/bfs.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using test::map_from_rows;
using test::task_of;

std::vector<const std::vector<int32_t>*> distances(DistanceCache& cache, const Task& t) {
  std::vector<const std::vector<int32_t>*> d;
  for (const int g : t.goals) d.push_back(&cache.to(g));
  return d;
}

constexpr GoalRule kRules[] = {GoalRule::kStay, GoalRule::kStandard};

TEST(PlanRefinerTest, RemovesADetourAndWaits) {
  // Robot 0 walks round the block and waits; robot 1 is out of its way.
  const auto m = map_from_rows({".....", ".@@@.", ".....", "....."});
  const Task t = task_of(*m, {{0, 0, 4, 0}, {0, 3, 4, 3}});
  const auto at = [&](int x, int y) { return m->node_at(x, y); };
  Plan p;
  ASSERT_EQ(sum_of_shortest_paths(*m, t), 8);
  p.paths = {{at(0, 0), at(0, 1), at(0, 2), at(1, 2), at(2, 2), at(2, 2), at(3, 2), at(4, 2),
              at(4, 1), at(4, 0)},
             {at(0, 3), at(1, 3), at(2, 3), at(3, 3), at(4, 3)}};
  for (const GoalRule rule : kRules) {
    ASSERT_TRUE(validate_plan(*m, t, p, true, rule).ok);
    DistanceCache cache(m);
    Plan refined = p;
    const RefineStats s = refine_plan(*m, t, distances(cache, t), rule, 50, 1, 0.2, refined);
    const PlanCheck check = validate_plan(*m, t, refined, true, rule);
    EXPECT_TRUE(check.ok) << check.error;
    EXPECT_EQ(s.cost_before, 13);
    EXPECT_EQ(refined.sum_of_costs(), 8) << to_string(rule);  // both shortest: 4 + 4
    EXPECT_EQ(s.cost_after, refined.sum_of_costs());
    EXPECT_GE(s.improved, 1);
  }
}

TEST(PlanRefinerTest, UnderTheStayRuleNoPathCrossesItsGoalEarly) {
  // Robot 0's goal is in robot 1's way: under the stay rule robot 0 must not
  // arrive before robot 1 has passed, and no refined path may pass over its
  // own goal before it ends there.
  const auto m = map_from_rows({"......", "@@@@@."});
  const Task t = task_of(*m, {{0, 0, 2, 0}, {1, 0, 5, 1}});
  LacamPlanner lacam(3);
  PlannerLimits limits;
  limits.time_limit_s = 10;
  limits.goal_rule = GoalRule::kStay;
  PlanResult r = lacam.solve(m, t, limits);
  ASSERT_TRUE(r.solved) << r.message;
  DistanceCache cache(m);
  Plan refined = r.plan;
  refine_plan(*m, t, distances(cache, t), GoalRule::kStay, 50, 2, 0.2, refined);
  const PlanCheck check = validate_plan(*m, t, refined, true, GoalRule::kStay);
  EXPECT_TRUE(check.ok) << check.error;
  for (int i = 0; i < 2; ++i) {
    const auto& path = refined.paths[i];
    for (size_t k = 0; k + 1 < path.size(); ++k) EXPECT_NE(path[k], t.goals[i]) << "robot " << i;
  }
  EXPECT_LE(refined.sum_of_costs(), r.plan.sum_of_costs());
}

TEST(PlanRefinerTest, DenseWarehousePlansStayValidAndNeverCostMore) {
  const auto m = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  for (uint64_t seed = 1; seed <= 2; ++seed) {
    RandomTaskSource tasks(m, 100, seed);
    Task t;
    tasks.make(0, t);
    for (const GoalRule rule : kRules) {
      PlannerLimits limits;
      limits.time_limit_s = 30;
      limits.max_steps = 2000;
      limits.goal_rule = rule;
      PlanResult r = LacamPlanner(seed).solve(m, t, limits);
      ASSERT_TRUE(r.solved) << r.message;
      DistanceCache cache(m);
      Plan refined = r.plan;
      const RefineStats s = refine_plan(*m, t, distances(cache, t), rule, 2000, seed, 0.5, refined);
      const PlanCheck check = validate_plan(*m, t, refined, true, rule);
      EXPECT_TRUE(check.ok) << to_string(rule) << ": " << check.error;
      EXPECT_LE(refined.sum_of_costs(), r.plan.sum_of_costs());
      EXPECT_EQ(s.cost_after, refined.sum_of_costs());
      EXPECT_GT(s.neighbourhoods, 0);
    }
  }
}

TEST(ScatterPathsTest, PathsRunFromStartToGoalWithinTheMarginAndMeetLessThanShortestOnes) {
  const auto m = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  RandomTaskSource tasks(m, 200, 5);
  Task t;
  tasks.make(0, t);
  DistanceCache cache(m);
  const auto d = distances(cache, t);
  const int margin = 10;
  const ScatterPaths spread(*m, t, d, 1, margin, 60.0);
  const ScatterPaths shortest(*m, t, d, 1, 0, 60.0);
  ASSERT_GE(spread.rounds(), 2);
  for (int i = 0; i < t.num_robots(); ++i) {
    const auto& p = spread.paths()[i];
    ASSERT_FALSE(p.empty());
    EXPECT_EQ(p.front(), t.starts[i]);
    EXPECT_EQ(p.back(), t.goals[i]);
    EXPECT_LE(static_cast<int>(p.size()) - 1, (*d[i])[t.starts[i]] + margin);
    for (size_t k = 0; k + 1 < p.size(); ++k) {
      EXPECT_EQ(action_between(*m, p[k], p[k + 1]) > 0, true) << "robot " << i;
      EXPECT_EQ(spread.next(i, p[k]), p[k + 1]);
    }
    EXPECT_EQ(spread.next(i, t.goals[i]), -1);
  }
  EXPECT_LT(spread.collisions(), shortest.collisions());
}

}  // namespace
}  // namespace gp
