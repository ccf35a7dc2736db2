// Plan: costs, the action between adjacent nodes, and the plan JSON.

#include "planners/plan.h"

#include <gtest/gtest.h>

#include "test_maps.h"

namespace gp {
namespace {

TEST(Plan, MakespanAndSumOfCostsCountArrivalSteps) {
  Plan p;
  EXPECT_EQ(p.makespan(), 0);
  EXPECT_EQ(p.sum_of_costs(), 0);
  p.paths = {{3}, {1, 2, 3, 4}, {5, 5}};
  EXPECT_EQ(p.makespan(), 3);
  EXPECT_EQ(p.sum_of_costs(), 0 + 3 + 1);
  EXPECT_EQ(p.at(0, 7), 3);
  EXPECT_EQ(p.at(1, 2), 3);
  EXPECT_EQ(p.at(1, 9), 4);
}

TEST(Plan, ActionBetweenAdjacentNodes) {
  const auto map = test::map_from_rows({"...", ".@.", "..."});
  const int c = map->node_at(1, 0);
  EXPECT_EQ(action_between(*map, c, c), kWait);
  EXPECT_EQ(action_between(*map, c, map->node_at(2, 0)), kEast);
  EXPECT_EQ(action_between(*map, c, map->node_at(0, 0)), kWest);
  const int w = map->node_at(0, 1);
  EXPECT_EQ(action_between(*map, w, map->node_at(0, 0)), kNorth);
  EXPECT_EQ(action_between(*map, w, map->node_at(0, 2)), kSouth);
  EXPECT_EQ(action_between(*map, c, map->node_at(0, 2)), -1);  // not adjacent
  EXPECT_EQ(action_between(*map, c, map->node_at(2, 1)), -1);  // diagonal
}

TEST(Plan, JsonUsesMovingAiCoordinates) {
  const auto map = test::map_from_rows({"...", "@.."});
  Task task;
  task.starts = {map->node_at(0, 0), map->node_at(2, 1)};
  task.goals = {map->node_at(1, 1), map->node_at(2, 1)};
  Plan plan;
  plan.paths = {{map->node_at(0, 0), map->node_at(1, 0), map->node_at(1, 1)}, {map->node_at(2, 1)}};
  EXPECT_EQ(plan_json(*map, "maps/a \"b\".map", "pibt", task, plan),
            "{\"map\": \"maps/a \\\"b\\\".map\", \"method\": \"pibt\", \"agents\": [\n"
            "  {\"start\":[0,0],\"goal\":[1,1],\"path\":[[0,0],[1,0],[1,1]]},\n"
            "  {\"start\":[2,1],\"goal\":[2,1],\"path\":[[2,1]]}\n"
            "]}\n");
  EXPECT_EQ(plan_json(*map, "m", "cbs", Task{}, Plan{}),
            "{\"map\": \"m\", \"method\": \"cbs\", \"agents\": []}\n");
}

}  // namespace
}  // namespace gp
