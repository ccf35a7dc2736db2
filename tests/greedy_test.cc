// The greedy baseline: shortest paths when alone, waiting when blocked, only
// legal actions, reproducible from the seed.

#include "eval/greedy_controller.h"

#include <gtest/gtest.h>

#include "planners/distance_table.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

std::shared_ptr<const GridMap> warehouse(int size) {
  WarehouseSpec spec;
  spec.width = spec.height = size;
  return std::make_shared<const GridMap>(generate_warehouse(spec));
}

Task random_task(const std::shared_ptr<const GridMap>& map, int robots, uint64_t episode) {
  RandomTaskSource source(map, robots, 11);
  Task task;
  source.make(episode, task);
  return task;
}

// Runs one episode; checks every action against the mask on the way.
EpisodeMetrics run(GreedyController& c, const std::shared_ptr<const GridMap>& map, const Task& task,
                   uint64_t seed, int max_steps = 500) {
  SimConfig cfg;
  cfg.max_steps = max_steps;
  WarehouseSim sim(map, cfg, task.num_robots(), 0);
  sim.reset(task);
  c.begin_episode(sim, seed);
  const int n = task.num_robots();
  std::vector<uint8_t> actions(n), mask(n * kNumActions);
  while (!sim.over()) {
    c.act(sim, actions.data());
    sim.action_mask(mask.data());
    for (int i = 0; i < n; ++i) {
      EXPECT_LT(actions[i], kNumActions);
      EXPECT_TRUE(mask[i * kNumActions + actions[i]]) << "robot " << i << " t=" << sim.t();
      if (sim.done()[i]) {
        EXPECT_EQ(actions[i], kWait) << "done robot " << i;
      }
    }
    sim.step(actions.data());
  }
  return sim.metrics();
}

TEST(Greedy, NameAndEpsilonRange) {
  EXPECT_EQ(GreedyController().name(), "greedy");
  EXPECT_NO_THROW(GreedyController(0.0));
  EXPECT_NO_THROW(GreedyController(1.0));
  EXPECT_THROW(GreedyController(-0.1), std::invalid_argument);
  EXPECT_THROW(GreedyController(1.5), std::invalid_argument);
}

TEST(Greedy, WithoutEpsilonALoneRobotTakesAShortestPath) {
  const auto map = warehouse(40);
  DistanceCache dist(map);
  GreedyController greedy(0.0);
  for (uint64_t e = 0; e < 10; ++e) {
    const Task task = random_task(map, 1, e);
    const EpisodeMetrics m = run(greedy, map, task, e);
    ASSERT_TRUE(m.all_arrived());
    EXPECT_EQ(m.makespan, dist.distance(task.starts[0], task.goals[0]));
    EXPECT_EQ(m.moves_of_arrived, m.makespan);
  }
}

TEST(Greedy, WaitsWhenItsOnlyCloserCellIsOccupied) {
  // Robot 1 is done on (2,0) in a dead-end corridor; robot 0 behind it wants
  // (3,0) and can only wait.
  const auto map = test::map_from_rows({"....", "@@@@"});
  Task task;
  task.starts = {map->node_at(1, 0), map->node_at(2, 0)};
  task.goals = {map->node_at(3, 0), map->node_at(2, 0)};
  GreedyController greedy(0.0);
  const EpisodeMetrics m = run(greedy, map, task, 3, 20);
  EXPECT_EQ(m.arrived, 1);
  EXPECT_EQ(m.collisions(), 0);  // it never even tried
  EXPECT_EQ(m.illegal_actions, 0);
}

TEST(Greedy, ManyRobotsNeverTakeIllegalActions) {
  const auto map = warehouse(20);
  for (double eps : {0.0, 0.1, 0.5, 1.0}) {
    GreedyController greedy(eps);
    for (uint64_t e = 0; e < 3; ++e) {
      const EpisodeMetrics m = run(greedy, map, random_task(map, 40, e), e, 150);
      EXPECT_EQ(m.illegal_actions, 0);
    }
  }
}

TEST(Greedy, MostRobotsArriveOnAModestFloor) {
  // docs/design.md, "The greedy floor": about 99% with 30 robots on a 40x40 warehouse.
  const auto map = warehouse(40);
  GreedyController greedy;
  double success = 0;
  for (uint64_t e = 0; e < 5; ++e)
    success += run(greedy, map, random_task(map, 30, e), e).success_rate();
  EXPECT_GT(success / 5, 80.0);
}

TEST(Greedy, TheSeedDeterminesTheEpisode) {
  const auto map = warehouse(20);
  const Task task = random_task(map, 30, 0);
  GreedyController a, b;
  const EpisodeMetrics ma = run(a, map, task, 5), mb = run(b, map, task, 5);
  EXPECT_EQ(ma.sum_of_costs, mb.sum_of_costs);
  EXPECT_EQ(ma.collisions(), mb.collisions());
  EXPECT_EQ(ma.moves_of_arrived, mb.moves_of_arrived);
  // Reusing one controller gives the same episode again.
  const EpisodeMetrics again = run(a, map, task, 5);
  EXPECT_EQ(again.sum_of_costs, ma.sum_of_costs);
}

}  // namespace
}  // namespace gp
