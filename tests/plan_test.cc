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

TEST(Plan, JsonUsesMovingAiCoordinatesAndRecordsTheOutcome) {
  const auto map = test::map_from_rows({"...", "@.."});
  Task task;
  task.starts = {map->node_at(0, 0), map->node_at(2, 1)};
  task.goals = {map->node_at(1, 1), map->node_at(2, 1)};
  Plan plan;
  plan.paths = {{map->node_at(0, 0), map->node_at(1, 0), map->node_at(1, 1)}, {map->node_at(2, 1)}};
  PlanOutcome o;
  o.seed = 7;
  o.episode = 3;
  o.max_steps = 20;
  o.steps = 2;
  o.arrival = {2, 0};
  o.arrived = 2;
  o.makespan = 2;
  o.sum_of_costs = 2;
  o.moves_of_arrived = 2;
  EXPECT_EQ(plan_json(*map, "maps/a \"b\".map", "pibt", task, plan, o),
            "{\"format\":\"graphprox-plan\",\"version\":2,\"map\":\"maps/a \\\"b\\\".map\","
            "\"map_size\":[3,2],\"method\":\"pibt\",\"seed\":7,\"episode\":3,\"max_steps\":20,"
            "\"goal_rule\":\"stay\",\"steps\":2,\"finished\":true,\"planner_solved\":null,"
            "\"timed_out\":false,\"metrics\":{\"robots\":2,\"arrived\":2,\"makespan\":2,"
            "\"sum_of_costs\":2,\"moves_of_arrived\":2,\"vertex_collisions\":0,"
            "\"edge_collisions\":0,\"illegal_actions\":0,\"walled_off\":0},\"agents\": [\n"
            "  {\"start\":[0,0],\"goal\":[1,1],\"arrival\":2,\"path\":[[0,0],[1,0],[1,1]]},\n"
            "  {\"start\":[2,1],\"goal\":[2,1],\"arrival\":0,\"path\":[[2,1]]}\n"
            "]}\n");
}

TEST(Plan, JsonWritesUnarrivedRobotsAsNullAndEmbedsGeneratedGrids) {
  const auto map = test::map_from_rows({"..", "@."});
  Task task;
  task.starts = {map->node_at(0, 0)};
  task.goals = {map->node_at(1, 1)};
  Plan plan;
  plan.paths = {{map->node_at(0, 0), map->node_at(0, 0), map->node_at(0, 0)}};
  PlanOutcome o;
  o.max_steps = 2;
  o.steps = 2;
  o.arrival = {std::nullopt};
  o.planner_solved = false;
  o.timed_out = true;
  o.makespan = 2;
  o.sum_of_costs = 2;
  o.embed_grid = true;
  const std::string json = plan_json(*map, "warehouse", "cbs", task, plan, o);
  EXPECT_NE(json.find("\"grid\":[\"..\",\"@.\"]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"finished\":false,\"planner_solved\":false,\"timed_out\":true"),
            std::string::npos)
      << json;
  EXPECT_NE(
      json.find("{\"start\":[0,0],\"goal\":[1,1],\"arrival\":null,\"path\":[[0,0],[0,0],[0,0]]}"),
      std::string::npos)
      << json;
  const std::string empty = plan_json(*map, "m", "cbs", Task{}, Plan{}, PlanOutcome{});
  EXPECT_EQ(empty.rfind("{\"format\":\"graphprox-plan\",\"version\":2,", 0), 0u) << empty;
  EXPECT_EQ(empty.substr(empty.size() - 14), "\"agents\": []}\n") << empty;
}

}  // namespace
}  // namespace gp
