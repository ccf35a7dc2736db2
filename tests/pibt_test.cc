// PIBT: every plan is checked by the independent validator and executed in
// the simulator; the flagship instance is 300 robots on the MovingAI
// warehouse map. No wall-clock assertions.

#include "allocation_counter.h"

#include "planners/pibt.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "eval/greedy_controller.h"
#include "eval/pibt_controller.h"
#include "features/featuriser.h"
#include "planners/plan_validator.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "warehouse/floor_families.h"
#include "warehouse/movingai.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using ::testing::HasSubstr;

const std::string kDataDir = GRAPHPROX_DATA_DIR;

std::shared_ptr<const GridMap> benchmark_map() {
  return std::make_shared<const GridMap>(
      read_movingai_map(kDataDir + "/warehouse-10-20-10-2-1.map"));
}

// The first `robots` rows of the first random scenario.
Task benchmark_task(const std::shared_ptr<const GridMap>& map, int robots) {
  ScenarioTaskSource source(
      map, read_movingai_scen(kDataDir + "/warehouse-10-20-10-2-1-random-1.scen"), robots, 0);
  Task task;
  source.make(0, task);
  return task;
}

std::shared_ptr<const GridMap> warehouse(int size, uint64_t seed = 0) {
  WarehouseSpec spec;
  spec.width = spec.height = size;
  spec.seed = seed;
  return std::make_shared<const GridMap>(generate_warehouse(spec));
}

Task random_task(const std::shared_ptr<const GridMap>& map, int robots, uint64_t seed) {
  RandomTaskSource source(map, robots, seed);
  Task task;
  source.make(0, task);
  return task;
}

using test::task_of;

// Marks the robots standing on their goals as done, for good.
void mark_arrivals(const std::vector<int32_t>& pos, const Task& task, std::vector<uint8_t>& done) {
  for (size_t i = 0; i < done.size(); ++i) done[i] = done[i] || pos[i] == task.goals[i];
}

// A maze of 1-wide corridors with 30 robots, where nearly every cell cuts the
// floor and PIBT holds robots back for long stretches: the hold-limit tests'
// floor.
struct HoldMaze {
  std::shared_ptr<const GridMap> map =
      std::make_shared<const GridMap>(generate_floor(FloorFamily::kMaze, 24, 24, 5));
  int n = 30;
  Task task = random_task(map, n, 4);
};

PlannerLimits limits(int max_steps = 2000) {
  PlannerLimits l;
  l.max_steps = max_steps;
  return l;
}

// Replays a plan in the simulator: every robot arrives when its path ends,
// and nothing is blocked.
void expect_executes_cleanly(const std::shared_ptr<const GridMap>& map, const Task& task,
                             const Plan& plan) {
  SimConfig cfg;
  cfg.max_steps = plan.makespan() + 1;
  WarehouseSim sim(map, cfg, task.num_robots(), 0);
  sim.reset(task);
  std::vector<uint8_t> actions(task.num_robots());
  for (int t = 0; !sim.over(); ++t) {
    for (int i = 0; i < task.num_robots(); ++i) {
      const int a = action_between(*map, plan.at(i, t), plan.at(i, t + 1));
      ASSERT_GE(a, 0) << "robot " << i << " t=" << t;
      actions[i] = static_cast<uint8_t>(a);
    }
    sim.step(actions.data());
    for (int i = 0; i < task.num_robots(); ++i) {
      ASSERT_EQ(sim.positions()[i], plan.at(i, t + 1)) << "robot " << i << " t=" << t + 1;
    }
  }
  const EpisodeMetrics& m = sim.metrics();
  EXPECT_EQ(m.collisions(), 0);
  EXPECT_EQ(m.illegal_actions, 0);
  EXPECT_TRUE(m.all_arrived());
  EXPECT_EQ(m.makespan, plan.makespan());
  EXPECT_EQ(m.sum_of_costs, plan.sum_of_costs());
}

PlanResult solve_and_check(const std::shared_ptr<const GridMap>& map, const Task& task,
                           uint64_t seed = 1, int attempts = 8, int max_steps = 2000) {
  PibtPlanner pibt(seed, attempts);
  PlanResult r = pibt.solve(map, task, limits(max_steps));
  EXPECT_TRUE(r.solved) << r.message;
  EXPECT_FALSE(r.timed_out);
  const PlanCheck c = validate_plan(*map, task, r.plan);
  EXPECT_TRUE(c.ok) << c.error;
  return r;
}

TEST(Pibt, OneRobotTakesAShortestPath) {
  const auto map = test::map_from_rows({"......", ".@@@@.", "......"});
  const Task task = task_of(*map, {{0, 0, 5, 2}});
  const PlanResult r = solve_and_check(map, task);
  EXPECT_EQ(r.plan.makespan(), 7);
}

TEST(Pibt, PreferencesBreakTiesAmongEquallyShortMovesOnly) {
  // From (1,1) to (3,3) north-west corner free: east and south are both
  // shortest, wait and the other two are not.
  const auto map = test::map_from_rows({".....", ".....", ".....", ".....", "....."});
  const int start = map->node_at(1, 1), goal = map->node_at(3, 3);
  PibtStepper pibt(map, 1);
  const uint8_t done = 0;
  int32_t next = -1;
  float preference[kNumActions] = {};
  for (const int favourite : {int{kEast}, int{kSouth}}) {
    for (uint64_t seed = 0; seed < 8; ++seed) {
      std::fill(preference, preference + kNumActions, 0.0f);
      preference[favourite] = 0.9f;
      pibt.reset(&goal, seed);
      pibt.set_preferences(preference);
      pibt.step(&start, &goal, &done, &next);
      EXPECT_EQ(next, map->next(start, favourite)) << "seed " << seed;
    }
  }
  // Preferring to wait, or to go back, does not beat a shorter move.
  for (const int favourite : {int{kWait}, int{kNorth}}) {
    std::fill(preference, preference + kNumActions, 0.0f);
    preference[favourite] = 1.0f;
    pibt.reset(&goal, 1);
    pibt.set_preferences(preference);
    pibt.step(&start, &goal, &done, &next);
    EXPECT_TRUE(next == map->next(start, kEast) || next == map->next(start, kSouth));
  }
  pibt.set_preferences(nullptr);
}

TEST(Pibt, TwoRobotsPassEachOtherUsingABay) {
  // A corridor with one side bay: one robot must step aside. Plain PIBT
  // fails here for some seeds; swap emulation backs off to the bay.
  const auto map = test::map_from_rows({".......", "@@@.@@@"});
  const Task task = task_of(*map, {{0, 0, 6, 0}, {6, 0, 0, 0}});
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const PlanResult r = solve_and_check(map, task, seed, /*attempts=*/1);
    EXPECT_THAT(r.message, HasSubstr("solved by roll-out 1"));
    expect_executes_cleanly(map, task, r.plan);
  }
}

TEST(Pibt, ARobotWaitsOffItsGoalUntilTheRobotBehindHasPassed) {
  // Robot 0's goal (2,0) is in a dead-end corridor on the way to robot 1's
  // goal (0,0). Arriving first would wall robot 1 off, so robot 0 lets robot
  // 1 overtake at the junction (4,2).
  const auto map = test::map_from_rows({".....", "@@@@.", "@@@..", "@@@@."});
  const Task task = task_of(*map, {{4, 2, 2, 0}, {4, 3, 0, 0}});
  for (uint64_t seed = 0; seed < 10; ++seed) {
    const PlanResult r = solve_and_check(map, task, seed, /*attempts=*/1);
    EXPECT_LE(r.plan.paths[1].size(), r.plan.paths[0].size());  // robot 1 first (or together)
    expect_executes_cleanly(map, task, r.plan);
  }
}

TEST(Pibt, TrainsHeadingBothWaysThroughACorridorGetPast) {
  // Ten robots fill the middle aisle's corridor between two junctions: six
  // head east, four west, face to face. With fixed tie-breakers the highest
  // robot pushes the whole train one way and a lower one pushes it back, for
  // good. Stalled robots redraw their ties, which gets most seeds out (6 of
  // these 60 failed before; the rest are robots held back from unsafe goals
  // with elapsed times too far apart for the ties to reorder them).
  std::vector<std::string> rows;
  for (int y = 0; y < 7; ++y) {
    std::string row(34, '.');
    if (y % 3 != 0)
      for (int x = 0; x < 34; ++x) row[x] = x % 11 == 0 ? '.' : '@';
    rows.push_back(row);
  }
  const auto map = test::map_from_rows(rows);
  const Task task = task_of(*map, {{12, 3, 30, 3},
                                   {13, 3, 31, 3},
                                   {14, 3, 32, 0},
                                   {15, 3, 33, 6},
                                   {16, 3, 29, 0},
                                   {17, 3, 28, 6},
                                   {18, 3, 1, 3},
                                   {19, 3, 2, 0},
                                   {20, 3, 3, 6},
                                   {21, 3, 4, 3}});
  int solved = 0;
  for (uint64_t seed = 0; seed < 60; ++seed) {
    PibtPlanner planner(seed, /*attempts=*/1);
    const PlanResult r = planner.solve(map, task, limits(1000));
    if (!r.solved) continue;
    ++solved;
    EXPECT_TRUE(validate_plan(*map, task, r.plan).ok) << "seed " << seed;
  }
  EXPECT_GE(solved, 57);
}

TEST(Pibt, ARobotThatStallsDrawsANewTieEverySixteenSteps) {
  // Robot 0 is boxed in between two done robots, so it never gets closer to
  // its goal: from its 17th step (16 without progress after the first) it
  // has a new tie. Robot 2, alone on the bottom row, walks to its goal and
  // keeps its tie.
  const auto map = test::map_from_rows({".....", "@@@@@", "....."});
  const Task task = task_of(*map, {{1, 0, 4, 0}, {0, 0, 0, 0}, {0, 2, 4, 2}, {2, 0, 2, 0}});
  PibtStepper pibt(map, task.num_robots());
  pibt.reset(task.goals.data(), 3);
  const double tie0 = pibt.tie(0), tie2 = pibt.tie(2);
  std::vector<int32_t> pos = task.starts, next(task.num_robots());
  std::vector<uint8_t> done = {0, 1, 0, 1};
  for (int step = 1; step <= 40; ++step) {
    pibt.step(pos.data(), task.goals.data(), done.data(), next.data());
    ASSERT_EQ(next[0], pos[0]);
    pos = next;
    done[2] = pos[2] == task.goals[2];
    EXPECT_EQ(pibt.tie_redrawn(0), step >= 17) << "step " << step;
    if (step == 16) {
      EXPECT_EQ(pibt.tie(0), tie0);
    } else if (step == 17) {
      EXPECT_NE(pibt.tie(0), tie0);
    }
  }
  EXPECT_TRUE(done[2]);
  EXPECT_FALSE(pibt.tie_redrawn(2));
  EXPECT_EQ(pibt.tie(2), tie2);
}

TEST(Pibt, RobotsStartingOnTheirGoalsStayAndAreWalkedAround) {
  // Robot 1 is done at t=0 in the middle of the top row; robot 0 must use the
  // bottom row of the ring.
  const auto map = test::map_from_rows({".....", ".@@@.", "....."});
  const Task task = task_of(*map, {{0, 0, 4, 0}, {2, 0, 2, 0}});
  const PlanResult r = solve_and_check(map, task);
  EXPECT_EQ(r.plan.paths[1].size(), 1u);
  EXPECT_EQ(r.plan.makespan(), 8);  // its table knows about robot 1 from the start
  expect_executes_cleanly(map, task, r.plan);
}

TEST(Pibt, ARobotBlockedByADoneRobotRepairsItsDistancesAndDetours) {
  // Robot 0 follows robot 1 along the top row; robot 1 stops on its goal
  // (3,0) for good, so robot 0 must turn back and go round the ring.
  const auto map = test::map_from_rows({".......", ".@@@@@.", "......."});
  const Task task = task_of(*map, {{0, 0, 6, 0}, {1, 0, 3, 0}});
  const PlanResult r = solve_and_check(map, task);
  EXPECT_THAT(r.message, HasSubstr("1 distance-table repairs"));
  EXPECT_EQ(r.plan.makespan(), 14);  // 2 steps in, 2 back, 10 round the ring
  expect_executes_cleanly(map, task, r.plan);
}

TEST(Pibt, StepperNeverProducesConflictsOnACrowdedFloor) {
  // Random positions, goals and done flags on a floor half full of robots:
  // each step's moves are adjacent, done robots stay, and no two robots meet
  // or swap.
  const auto map = warehouse(20);
  const int n = map->num_nodes() / 2;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Task task = random_task(map, n, seed);
    std::vector<uint8_t> done(n);
    Rng rng(seed);
    for (int i = 0; i < n; ++i) done[i] = rng.below(5) == 0;
    PibtStepper pibt(map, n);
    pibt.reset(task.goals.data(), seed);
    std::vector<int32_t> pos = task.starts, next(n);
    std::vector<int> seen(map->num_nodes(), -1), before(map->num_nodes(), -1);
    for (int step = 0; step < 30; ++step) {
      pibt.step(pos.data(), task.goals.data(), done.data(), next.data());
      std::fill(seen.begin(), seen.end(), -1);
      std::fill(before.begin(), before.end(), -1);
      for (int i = 0; i < n; ++i) before[pos[i]] = i;
      for (int i = 0; i < n; ++i) {
        ASSERT_GE(action_between(*map, pos[i], next[i]), 0) << "robot " << i;
        if (done[i]) {
          ASSERT_EQ(next[i], pos[i]) << "done robot " << i << " moved";
        }
        ASSERT_EQ(seen[next[i]], -1) << "robots " << seen[next[i]] << " and " << i << " meet";
        seen[next[i]] = i;
        const int j = before[next[i]];
        if (j >= 0 && j != i) {
          ASSERT_NE(next[j], pos[i]) << "robots " << i << " and " << j << " swap";
        }
      }
      pos = next;
    }
  }
}

// BFS distances to `goal` avoiding the nodes of done robots.
std::vector<int32_t> distances_around(const GridMap& map, int goal, const std::vector<int32_t>& pos,
                                      const std::vector<uint8_t>& done) {
  std::vector<uint8_t> wall(map.num_nodes(), 0);
  for (size_t i = 0; i < pos.size(); ++i) wall[pos[i]] = done[i];
  std::vector<int32_t> d(map.num_nodes(), kUnreachable), queue{goal};
  d[goal] = 0;
  for (size_t h = 0; h < queue.size(); ++h) {
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map.next(queue[h], a);
      if (u >= 0 && !wall[u] && d[u] == kUnreachable) {
        d[u] = d[queue[h]] + 1;
        queue.push_back(u);
      }
    }
  }
  return d;
}

TEST(Pibt, DistanceTablesStayExactAroundDoneRobots) {
  // The incremental repairs must agree with a fresh BFS after every step.
  const auto map = warehouse(40, 2);
  const int n = 120;
  const Task task = random_task(map, n, 2);
  PibtStepper pibt(map, n);
  pibt.reset(task.goals.data(), 2);
  std::vector<int32_t> pos = task.starts, next(n);
  std::vector<uint8_t> done(n, 0);
  for (int step = 0; step < 400 && pibt.repairs() < 2000; ++step) {
    mark_arrivals(pos, task, done);
    pibt.step(pos.data(), task.goals.data(), done.data(), next.data());
    if (step % 7 == 0) {  // checking every step is slow; every 7th covers plenty
      for (int i = 0; i < n; ++i) {
        if (done[i]) continue;
        const auto want = distances_around(*map, task.goals[i], pos, done);
        for (int v = 0; v < map->num_nodes(); ++v) {
          if (want[v] == kUnreachable && std::find(pos.begin(), pos.end(), v) != pos.end())
            continue;  // a done robot's node
          ASSERT_EQ(pibt.distances(i)[v], want[v])
              << "robot " << i << " node " << v << " step " << step;
        }
      }
    }
    pos = next;
  }
  EXPECT_GT(pibt.repairs(), 0);
}

TEST(Pibt, StepAllocatesNothingOnceWarm) {
  const auto map = warehouse(40, 1);
  const int n = 150;
  const Task task = random_task(map, n, 1);
  PibtStepper pibt(map, n);
  std::vector<int32_t> pos(n), next(n);
  std::vector<uint8_t> done(n);
  long during_steps = 0;
  for (int episode = 0; episode < 2; ++episode) {  // the first one warms up
    pibt.reset(task.goals.data(), 5);
    pos = task.starts;
    std::fill(done.begin(), done.end(), 0);
    for (int step = 0; step < 300; ++step) {
      mark_arrivals(pos, task, done);
      const long allocations = test::allocations_during(
          [&] { pibt.step(pos.data(), task.goals.data(), done.data(), next.data()); });
      if (episode == 1) during_steps += allocations;
      std::copy(next.begin(), next.end(), pos.begin());
    }
  }
  EXPECT_EQ(during_steps, 0);
}

TEST(Pibt, GeneratedWarehousesAllRobotsArrive) {
  struct Case {
    int size, robots;
  };
  for (const Case c : {Case{20, 10}, Case{20, 30}, Case{40, 50}, Case{40, 150}}) {
    for (uint64_t seed = 0; seed < 3; ++seed) {
      SCOPED_TRACE(std::to_string(c.size) + "x" + std::to_string(c.size) + ", " +
                   std::to_string(c.robots) + " robots, seed " + std::to_string(seed));
      const auto map = warehouse(c.size, seed);
      const Task task = random_task(map, c.robots, seed);
      const PlanResult r = solve_and_check(map, task, seed);
      expect_executes_cleanly(map, task, r.plan);
    }
  }
}

TEST(Pibt, ThreeHundredRobotsOnTheMovingAiWarehouse) {
  const auto map = benchmark_map();
  const Task task = benchmark_task(map, 300);
  const PlanResult r = solve_and_check(map, task);
  ASSERT_TRUE(r.solved) << r.message;
  std::cout << "[ info ] " << r.message << "; makespan " << r.plan.makespan() << ", sum of costs "
            << r.plan.sum_of_costs() << "\n";
  expect_executes_cleanly(map, task, r.plan);
  // Every robot needs at least its shortest-path distance.
  DistanceCache dist(map);
  for (int i = 0; i < task.num_robots(); ++i) {
    EXPECT_GE(static_cast<int>(r.plan.paths[i].size()) - 1,
              dist.distance(task.starts[i], task.goals[i]));
  }
}

TEST(Pibt, TheSeedDeterminesThePlan) {
  const auto map = warehouse(40);
  const Task task = random_task(map, 100, 3);
  PibtPlanner a(7), b(7), c(8);
  const Plan pa = a.solve(map, task, limits()).plan;
  EXPECT_EQ(pa.paths, b.solve(map, task, limits()).plan.paths);
  EXPECT_NE(pa.paths, c.solve(map, task, limits()).plan.paths);
}

TEST(Pibt, MaxStepsEndsEveryRolloutAsAFailureNotATimeout) {
  const auto map = warehouse(40);
  const Task task = random_task(map, 50, 1);
  PibtPlanner pibt(1, 3);
  const PlanResult r = pibt.solve(map, task, limits(5));
  EXPECT_FALSE(r.solved);
  EXPECT_FALSE(r.timed_out);
  EXPECT_THAT(r.message, HasSubstr("3 roll-outs failed (max_steps 5 reached"));
  EXPECT_EQ(r.plan.makespan(), 5);
  EXPECT_EQ(r.nodes_expanded, 15);
  const PlanCheck c = validate_plan(*map, task, r.plan, /*require_goals=*/false);
  EXPECT_TRUE(c.ok) << c.error;
}

TEST(Pibt, TheTimeLimitEndsTheRolloutAsATimeout) {
  const auto map = warehouse(40);
  const Task task = random_task(map, 50, 1);
  PlannerLimits l = limits();
  l.time_limit_s = 0.0;
  PibtPlanner pibt(1);
  const PlanResult r = pibt.solve(map, task, l);
  EXPECT_FALSE(r.solved);
  EXPECT_TRUE(r.timed_out);
  EXPECT_THAT(r.message, HasSubstr("time limit"));
  EXPECT_THAT(r.message, HasSubstr("1 roll-out failed"));  // no retry after the time is up
}

TEST(Pibt, AnUnreachableGoalFailsAtOnce) {
  const auto map = test::map_from_rows({"..@..", "..@.."});
  const Task task = task_of(*map, {{0, 0, 1, 1}, {0, 1, 4, 0}});
  PibtPlanner pibt;
  const PlanResult r = pibt.solve(map, task, limits());
  EXPECT_FALSE(r.solved);
  EXPECT_THAT(r.message, HasSubstr("robot 1 cannot reach its goal (4,0) from (0,1)"));
}

TEST(Pibt, MalformedTasksAreRejected) {
  const auto map = test::map_from_rows({"...."});
  PibtPlanner pibt;
  Task shared = task_of(*map, {{0, 0, 3, 0}, {1, 0, 3, 0}});
  EXPECT_THROW(pibt.solve(map, shared, limits()), std::invalid_argument);
  Task off = task_of(*map, {{0, 0, 3, 0}});
  off.goals[0] = 99;
  EXPECT_THROW(pibt.solve(map, off, limits()), std::invalid_argument);
  EXPECT_THROW(PibtPlanner(1, 0), std::invalid_argument);
}

// The controller, run online by the simulator.
EpisodeMetrics run_controller(Controller& c, const std::shared_ptr<const GridMap>& map,
                              const Task& task, SimConfig cfg, uint64_t seed) {
  WarehouseSim sim(map, cfg, task.num_robots(), seed);
  sim.reset(task);
  c.begin_episode(sim, seed);
  std::vector<uint8_t> actions(task.num_robots());
  while (!sim.over()) {
    c.act(sim, actions.data());
    sim.step(actions.data());
  }
  return sim.metrics();
}

TEST(PibtController, ThreeHundredRobotsArriveWithoutCollisionsAndMatchThePlanner) {
  const auto map = benchmark_map();
  const Task task = benchmark_task(map, 300);
  PibtController controller;
  EXPECT_EQ(controller.name(), "pibt");
  SimConfig cfg;
  cfg.max_steps = 2000;
  const EpisodeMetrics m = run_controller(controller, map, task, cfg, 1);
  EXPECT_TRUE(m.all_arrived()) << m.arrived << " of " << m.robots;
  EXPECT_EQ(m.collisions(), 0);
  EXPECT_EQ(m.illegal_actions, 0);
  // Same algorithm, same seed: the same costs as the offline planner's first
  // roll-out. (Online there is no retry; this seed's roll-out succeeds.)
  PibtPlanner planner(1, /*attempts=*/1);
  const PlanResult r = planner.solve(map, task, limits());
  EXPECT_EQ(m.makespan, r.plan.makespan());
  EXPECT_EQ(m.sum_of_costs, r.plan.sum_of_costs());
}

TEST(PibtController, ReusedAcrossEpisodesAndMaps) {
  PibtController controller;
  SimConfig cfg;
  cfg.max_steps = 1000;
  for (int size : {20, 40, 20}) {
    const auto map = warehouse(size);
    for (uint64_t e = 0; e < 3; ++e) {
      const EpisodeMetrics m = run_controller(controller, map, random_task(map, 20, e), cfg, e);
      EXPECT_TRUE(m.all_arrived());
      EXPECT_EQ(m.collisions(), 0);
    }
  }
}

// The +pibt methods lend PIBT's repaired tables to the featuriser instead of
// letting it compute distances around parked robots again: every step of a
// dense episode, the features are the same either way.
// A simulator with n robots on the random task of `seed`, started, and a
// PibtController with its ties begun on it.
struct PibtBeside {
  PibtBeside(std::shared_ptr<const GridMap> map, int n, int max_steps, uint64_t seed)
      : sim(map, config(max_steps), n, seed) {
    sim.reset(random_task(map, n, seed));
    controller.begin_episode(sim, seed);
  }
  static SimConfig config(int max_steps) {
    SimConfig cfg;
    cfg.max_steps = max_steps;
    return cfg;
  }
  WarehouseSim sim;
  PibtController controller{PibtController::Ties::kSimulator};
};

TEST(PibtController, LentTablesGiveTheSameFeaturesAsTheFeaturisersOwn) {
  const auto map = warehouse(20);
  const int n = 60;
  PibtBeside run(map, n, 200, 4);
  WarehouseSim& sim = run.sim;
  PibtController& controller = run.controller;
  FeatureSpec spec;
  spec.direction_channels = spec.route_around_parked = spec.scale_free = spec.priority = true;
  Featuriser own(map, spec), lent(map, spec);
  FeatureBatch a, b;
  std::vector<uint8_t> actions(n);
  int parked_steps = 0;
  while (!sim.over()) {
    own.featurise(sim, a);
    lent.featurise(sim, b, controller.distances_around_done(sim));
    ASSERT_EQ(a.robot, b.robot) << "step " << sim.t();
    ASSERT_EQ(a.node, b.node) << "step " << sim.t();
    ASSERT_EQ(a.action_mask, b.action_mask) << "step " << sim.t();
    parked_steps += std::count(sim.done(), sim.done() + n, 1) > 0;
    controller.act(sim, actions.data());
    sim.step(actions.data());
  }
  EXPECT_GT(parked_steps, 10);
  // Lending does not change PIBT's moves: the same run as without.
  EXPECT_TRUE(sim.metrics().all_arrived());
}

TEST(Pibt, PrioritiesReadBeforeTheStepAreTheStepsOwn) {
  // One stepper reads its tables and priorities before each step (twice, as
  // a caller may), the other only steps: the same moves and priorities, and
  // the priorities show PIBT's own order (holds at elapsed 0, redrawn ties).
  const auto map = warehouse(20);
  const int n = 120;
  const Task task = random_task(map, n, 9);
  PibtStepper plain(map, n), reading(map, n);
  plain.reset(task.goals.data(), 9);
  reading.reset(task.goals.data(), 9);
  std::vector<int32_t> pos = task.starts, next_plain(n), next_reading(n);
  std::vector<uint8_t> done(n, 0);
  int held = 0, redrawn = 0;
  for (int step = 0; step < 150; ++step) {
    reading.update_tables(pos.data(), task.goals.data(), done.data());
    reading.update_priorities(pos.data(), task.goals.data(), done.data());
    const std::vector<float> before(reading.priorities(), reading.priorities() + n);
    reading.update_priorities(pos.data(), task.goals.data(), done.data());
    reading.step(pos.data(), task.goals.data(), done.data(), next_reading.data());
    plain.step(pos.data(), task.goals.data(), done.data(), next_plain.data());
    ASSERT_EQ(next_reading, next_plain) << "step " << step;
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(before[i], reading.priorities()[i]) << "step " << step << " robot " << i;
      ASSERT_EQ(before[i], static_cast<float>(plain.priority(i))) << "step " << step;
      held += !done[i] && reading.yielding(i) && before[i] < 1.0f;
      redrawn += reading.tie_redrawn(i);
    }
    pos = next_plain;
    mark_arrivals(pos, task, done);
  }
  EXPECT_GT(held, 0) << "no robot was held back: the case is not covered";
  EXPECT_GT(redrawn, 0) << "no tie was redrawn: the case is not covered";
}

TEST(Pibt, HoldPatienceLetsGoOfARobotHeldTooLongAndLeavesTheMovesAlone) {
  // On the hold maze, with a patience of 5 the flags the policy reads stay up
  // for 5 steps in a row at most; PIBT's own moves and yielding are those
  // without a patience.
  const HoldMaze maze;
  const auto& map = maze.map;
  const int n = maze.n;
  const Task& task = maze.task;
  PibtStepper patient(map, n), plain(map, n);
  patient.set_hold_limits({5, 0});
  EXPECT_THROW(patient.set_hold_limits({-1, 0}), std::invalid_argument);
  std::vector<int32_t> pos, next_patient(n), next_plain(n);
  int released = 0;
  for (int round = 0; round < 2; ++round) {  // the patience outlives reset()
    patient.reset(task.goals.data(), 3);
    plain.reset(task.goals.data(), 3);
    pos = task.starts;
    std::vector<uint8_t> done(n, 0);
    std::vector<int> run(n, 0);
    for (int step = 0; step < 150; ++step) {
      patient.update_priorities(pos.data(), task.goals.data(), done.data());
      plain.update_priorities(pos.data(), task.goals.data(), done.data());
      for (int i = 0; i < n; ++i) {
        if (done[i]) continue;
        SCOPED_TRACE("round " + std::to_string(round) + " step " + std::to_string(step) +
                     " robot " + std::to_string(i));
        ASSERT_EQ(patient.yielding(i), plain.yielding(i));
        EXPECT_EQ(plain.held()[i] != 0, plain.yielding(i));
        run[i] = plain.yielding(i) ? run[i] + 1 : 0;
        EXPECT_EQ(patient.held()[i] != 0, run[i] > 0 && run[i] <= 5);
        released += run[i] > 5;
      }
      patient.step(pos.data(), task.goals.data(), done.data(), next_patient.data());
      plain.step(pos.data(), task.goals.data(), done.data(), next_plain.data());
      ASSERT_EQ(next_patient, next_plain) << "step " << step;
      pos = next_plain;
      mark_arrivals(pos, task, done);
    }
  }
  EXPECT_GT(released, 20) << "no robot was held for longer than the patience";
}

TEST(Pibt, ProtectedStallLetsGoOfAHoldOnceTheRobotItProtectsStopsComingCloser) {
  // The hold maze. With a protected stall of 5 a held robot's flag stays up
  // while the robot it protects has come closer to its goal than ever since
  // its table last changed (counted here from distances()) within the last
  // 5 steps, however long the hold; PIBT's own moves do not change. With a
  // patience of 8 as well, the flag stays up for 8 steps, and beyond them
  // while the protected robot keeps coming closer.
  const HoldMaze maze;
  const auto& map = maze.map;
  const int n = maze.n;
  const Task& task = maze.task;
  PibtStepper limited(map, n), both(map, n), plain(map, n);
  limited.set_hold_limits({0, 5});
  both.set_hold_limits({8, 5});
  EXPECT_THROW(limited.set_hold_limits({0, -1}), std::invalid_argument);
  limited.reset(task.goals.data(), 3);
  both.reset(task.goals.data(), 3);
  plain.reset(task.goals.data(), 3);
  std::vector<int32_t> pos = task.starts, next_limited(n), next_both(n), next_plain(n);
  std::vector<uint8_t> done(n, 0);
  std::vector<int32_t> closest(n, std::numeric_limits<int32_t>::max()), stall(n, 0), run(n, 0);
  std::vector<std::vector<int32_t>> tables(n);
  int retabled = 0;
  int released = 0, kept_long = 0, extended = 0;
  for (int step = 0; step < 200; ++step) {
    limited.update_priorities(pos.data(), task.goals.data(), done.data());
    both.update_priorities(pos.data(), task.goals.data(), done.data());
    plain.update_priorities(pos.data(), task.goals.data(), done.data());
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      const int32_t* table = limited.distances(i);
      const bool changed =
          !tables[i].empty() && !std::equal(tables[i].begin(), tables[i].end(), table);
      tables[i].assign(table, table + map->num_nodes());
      retabled += changed;
      const int32_t d = table[pos[i]];
      stall[i] = changed || d < closest[i] ? 0 : stall[i] + 1;
      closest[i] = changed ? d : std::min(closest[i], d);
    }
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      SCOPED_TRACE("step " + std::to_string(step) + " robot " + std::to_string(i));
      ASSERT_EQ(limited.yielding(i), plain.yielding(i));
      run[i] = plain.yielding(i) ? run[i] + 1 : 0;
      if (!plain.yielding(i)) {
        EXPECT_FALSE(limited.held()[i]);
        EXPECT_FALSE(both.held()[i]);
        continue;
      }
      const int k = limited.protects(i);
      ASSERT_GE(k, 0) << "a held robot protects no one";
      ASSERT_NE(k, i);
      ASSERT_FALSE(done[k]);
      ASSERT_EQ(both.protects(i), k);
      EXPECT_EQ(limited.held()[i] != 0, stall[k] <= 5);
      EXPECT_EQ(both.held()[i] != 0, run[i] <= 8 || stall[k] <= 5);
      released += stall[k] > 5;
      kept_long += run[i] > 5 && stall[k] <= 5;
      extended += run[i] > 8 && stall[k] <= 5;
    }
    both.step(pos.data(), task.goals.data(), done.data(), next_both.data());
    limited.step(pos.data(), task.goals.data(), done.data(), next_limited.data());
    plain.step(pos.data(), task.goals.data(), done.data(), next_plain.data());
    ASSERT_EQ(next_limited, next_plain) << "step " << step;
    ASSERT_EQ(next_both, next_plain) << "step " << step;
    pos = next_plain;
    mark_arrivals(pos, task, done);
  }
  EXPECT_GT(retabled, 0) << "no table was repaired: the case is not covered";
  EXPECT_GT(released, 20) << "no hold outlasted the protected robot's progress";
  EXPECT_GT(kept_long, 0) << "no hold lasted longer than the stall limit: the case is not covered";
  EXPECT_GT(extended, 0) << "no hold outlasted the patience: the case is not covered";
}

// Whether every route of a robot from `from` to `to` on `map`, around the
// nodes in `blocked`, passes `cut`: breadth-first, the test's own.
bool every_route_passes(const GridMap& map, int from, int to, int cut,
                        const std::vector<uint8_t>& blocked) {
  if (from == cut || to == cut) return true;
  std::vector<uint8_t> seen(static_cast<size_t>(map.num_nodes()), 0);
  std::vector<int> queue = {from};
  seen[from] = 1;
  for (size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    if (v == to) return false;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map.next_table()[v * kNumActions + a];
      if (u < 0 || u == cut || blocked[u] || seen[u]) continue;
      seen[u] = 1;
      queue.push_back(u);
    }
  }
  return true;
}

TEST(Pibt, InTheWayReleaseLetsGoOnlyOfHoldsThatStandOnEveryRouteOfTheProtectedRobot) {
  // The hold maze, protected stall 5. With only_in_the_way, a
  // held robot past the stall is let go only when every route of the robot
  // it protects, around the done robots, passes the held robot's node; the
  // other holds last as long as PIBT's. PIBT's own moves do not change.
  const HoldMaze maze;
  const auto& map = maze.map;
  const int n = maze.n;
  const Task& task = maze.task;
  PibtStepper limited(map, n), in_the_way(map, n);
  limited.set_hold_limits({0, 5});
  in_the_way.set_hold_limits({0, 5, true});
  limited.reset(task.goals.data(), 3);
  in_the_way.reset(task.goals.data(), 3);
  std::vector<int32_t> pos = task.starts, next_limited(n), next_way(n);
  std::vector<uint8_t> done(n, 0), blocked(static_cast<size_t>(map->num_nodes()), 0);
  int released = 0, kept = 0;
  for (int step = 0; step < 200; ++step) {
    limited.update_priorities(pos.data(), task.goals.data(), done.data());
    in_the_way.update_priorities(pos.data(), task.goals.data(), done.data());
    for (int i = 0; i < n; ++i) blocked[pos[i]] = done[i];
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      SCOPED_TRACE("step " + std::to_string(step) + " robot " + std::to_string(i));
      ASSERT_EQ(in_the_way.yielding(i), limited.yielding(i));
      if (!limited.yielding(i)) {
        EXPECT_FALSE(in_the_way.held()[i]);
        continue;
      }
      const int k = limited.protects(i);
      ASSERT_EQ(in_the_way.protects(i), k);
      if (limited.held()[i]) {  // within the stall: held either way
        EXPECT_TRUE(in_the_way.held()[i]);
        continue;
      }
      const bool in_way = every_route_passes(*map, pos[k], task.goals[k], pos[i], blocked);
      EXPECT_EQ(in_the_way.held()[i] == 0, in_way);
      released += in_way;
      kept += !in_way;
    }
    limited.step(pos.data(), task.goals.data(), done.data(), next_limited.data());
    in_the_way.step(pos.data(), task.goals.data(), done.data(), next_way.data());
    ASSERT_EQ(next_way, next_limited) << "step " << step;
    pos = next_limited;
    mark_arrivals(pos, task, done);
  }
  EXPECT_GT(released, 0) << "no stalled hold stood in the way: the case is not covered";
  EXPECT_GT(kept, 0) << "every stalled hold stood in the way: the case is not covered";
}

TEST(Pibt, TrappedReleaseLetsGoOnlyOfHoldsWithNoMoveButTheGoal) {
  // The hold maze, protected stall 5. With only_when_trapped, a held robot
  // past the stall is let go only when every neighbour of its node but its
  // goal is a wall, a done robot or a robot standing there; the other holds
  // last as long as PIBT's. PIBT's own moves do not change.
  const HoldMaze maze;
  const auto& map = maze.map;
  const int n = maze.n;
  const Task& task = maze.task;
  PibtStepper limited(map, n), trapped(map, n);
  limited.set_hold_limits({0, 5});
  HoldLimits when_trapped{0, 5};
  when_trapped.only_when_trapped = true;
  trapped.set_hold_limits(when_trapped);
  limited.reset(task.goals.data(), 3);
  trapped.reset(task.goals.data(), 3);
  std::vector<int32_t> pos = task.starts, next_limited(n), next_trapped(n);
  std::vector<uint8_t> done(n, 0);
  int released = 0, kept = 0;
  for (int step = 0; step < 200; ++step) {
    limited.update_priorities(pos.data(), task.goals.data(), done.data());
    trapped.update_priorities(pos.data(), task.goals.data(), done.data());
    std::vector<uint8_t> taken(static_cast<size_t>(map->num_nodes()), 0);
    for (int i = 0; i < n; ++i) taken[pos[i]] = 1;
    for (int i = 0; i < n; ++i) {
      if (done[i] || !limited.yielding(i)) continue;
      SCOPED_TRACE("step " + std::to_string(step) + " robot " + std::to_string(i));
      if (limited.held()[i]) {  // within the stall: held either way
        EXPECT_TRUE(trapped.held()[i]);
        continue;
      }
      bool no_move = true;
      for (int a = 1; a < kNumActions; ++a) {
        const int u = map->next(pos[i], a);
        no_move = no_move && (u < 0 || u == task.goals[i] || taken[u]);
      }
      EXPECT_EQ(trapped.held()[i] == 0, no_move);
      released += no_move;
      kept += !no_move;
    }
    limited.step(pos.data(), task.goals.data(), done.data(), next_limited.data());
    trapped.step(pos.data(), task.goals.data(), done.data(), next_trapped.data());
    ASSERT_EQ(next_trapped, next_limited) << "step " << step;
    pos = next_limited;
    mark_arrivals(pos, task, done);
  }
  EXPECT_GT(released, 0) << "no stalled hold was trapped: the case is not covered";
  EXPECT_GT(kept, 0) << "every stalled hold was trapped: the case is not covered";
}

TEST(Pibt, ArrivalsThatWallARobotOffOnlyTogetherAreCaught) {
  // Robots 0 and 1 stand beside goals that close column 2 between them; robot
  // 2 must cross it. Either arrival alone leaves a way round, so the goal rule
  // holds neither back; the second to arrive in a step does not fit.
  const auto map = test::map_from_rows({".....", "....."});
  const Task task = test::task_of(*map, {{3, 0, 2, 0}, {3, 1, 2, 1}, {0, 0, 4, 0}});
  PibtStepper pibt(map, 3);
  pibt.reset(task.goals.data(), 1);
  std::vector<int32_t> next(3);
  const std::vector<uint8_t> done(3, 0);
  pibt.step(task.starts.data(), task.goals.data(), done.data(), next.data());
  EXPECT_FALSE(pibt.yielding(0));
  EXPECT_FALSE(pibt.yielding(1));
  EXPECT_THROW(pibt.arrival_fits(0), std::logic_error);
  for (const auto& [first, second] : {std::pair{0, 1}, std::pair{1, 0}}) {
    pibt.begin_arrivals(task.starts.data());
    EXPECT_TRUE(pibt.arrival_fits(first));
    EXPECT_TRUE(pibt.arrival_fits(second));
    pibt.note_arrival(first);
    EXPECT_FALSE(pibt.arrival_fits(second)) << "robot " << second << " after " << first;
    EXPECT_TRUE(pibt.arrival_fits(2));  // its goal closes nothing
    pibt.end_arrivals();
  }
  // A robot the goal rule holds back on its own is left to its hold.
  const auto corridor = test::map_from_rows({"....."});
  const Task walled = test::task_of(*corridor, {{1, 0, 2, 0}, {0, 0, 4, 0}, {4, 0, 3, 0}});
  PibtStepper held(corridor, 3);
  held.reset(walled.goals.data(), 1);
  held.step(walled.starts.data(), walled.goals.data(), done.data(), next.data());
  ASSERT_TRUE(held.yielding(0));
  held.begin_arrivals(walled.starts.data());
  held.note_arrival(2);
  EXPECT_TRUE(held.arrival_fits(0));
  held.end_arrivals();
}

TEST(PibtController, PrioritiesFollowTheRobotsWhenTheCallerMovesThem) {
  // A caller that reads PIBT's priorities but moves the robots itself (a
  // policy with FeatureSpec::pibt_priority): act() keeps them current, and
  // a robot off its goal gains one whole step per step unless PIBT holds it
  // (elapsed 0) or it arrives.
  const auto map = warehouse(20);
  const int n = 40;
  PibtBeside run(map, n, 60, 5);
  WarehouseSim& sim = run.sim;
  PibtController& controller = run.controller;
  GreedyController greedy;
  greedy.begin_episode(sim, 5);
  std::vector<uint8_t> moves(n), ignored(n);
  std::vector<float> last(n, 0.0f);
  int grew = 0;
  while (!sim.over()) {
    const float* p = controller.priorities(sim);
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(p[i], 0.0f);
      if (sim.t() > 0 && !sim.done()[i] && p[i] >= 1.0f) {
        // The whole steps only: a robot that stalls gets a new tie.
        EXPECT_EQ(std::floor(p[i]), std::floor(last[i]) + 1.0f)
            << "step " << sim.t() << " robot " << i;
        ++grew;
      }
    }
    std::copy(p, p + n, last.begin());
    controller.act(sim, ignored.data());
    greedy.act(sim, moves.data());
    sim.step(moves.data());
  }
  EXPECT_GT(grew, 100);
}

TEST(PibtController, LifelongGoalsRunWithoutCollisions) {
  const auto map = warehouse(40);
  SimConfig cfg;
  cfg.max_steps = 300;
  cfg.lifelong_goals = true;
  PibtController controller;
  const EpisodeMetrics m = run_controller(controller, map, random_task(map, 80, 2), cfg, 2);
  EXPECT_EQ(m.collisions(), 0);
  EXPECT_GT(m.goals_reached, 80);
}

}  // namespace
}  // namespace gp

namespace gp {
namespace {

// Given the ties its seeded reset draws (as floats, as a simulator holds
// them), the stepper makes the same moves.
TEST(Pibt, GivenTiesEqualToTheSeededOnesMakeTheSameMoves) {
  const auto map = warehouse(20);
  const int n = 40;
  const Task task = random_task(map, n, 3);
  PibtStepper seeded(map, n), given(map, n);
  seeded.reset(task.goals.data(), 17);
  std::vector<float> ties(n);
  for (int i = 0; i < n; ++i) {
    ties[i] = static_cast<float>(seeded.tie(i));
    ASSERT_GE(ties[i], 0.0f);
    ASSERT_LT(ties[i], 1.0f);
  }
  given.reset(task.goals.data(), 17, ties.data());
  for (int i = 0; i < n; ++i) EXPECT_EQ(given.tie(i), static_cast<double>(ties[i]));
  std::vector<int32_t> pos_a = task.starts, pos_b = task.starts, next_a(n), next_b(n);
  std::vector<uint8_t> done(n, 0);
  for (int step = 0; step < 40; ++step) {
    seeded.step(pos_a.data(), task.goals.data(), done.data(), next_a.data());
    given.step(pos_b.data(), task.goals.data(), done.data(), next_b.data());
    ASSERT_EQ(next_a, next_b) << "step " << step;
    pos_a = next_a;
    pos_b = next_b;
  }
  std::vector<float> bad(n, 0.5f);
  bad[3] = 1.0f;
  EXPECT_THROW(given.reset(task.goals.data(), 17, bad.data()), std::invalid_argument);
}

// PIBT run beside a simulator with the simulator's ties orders the robots as
// the simulator's priorities do (PIBT's elapsed counts the step it plans, one
// more than the simulator's for a robot that has not arrived yet).
TEST(Pibt, WithTheSimulatorsTiesItsPriorityOrderIsTheSimulators) {
  const auto map = warehouse(24);
  const int n = 12;
  for (const bool lifelong : {false, true}) {
    SimConfig cfg;
    cfg.lifelong_goals = lifelong;
    cfg.max_steps = 60;
    WarehouseSim sim(map, cfg, n, 5);
    sim.reset(random_task(map, n, 9));
    PibtStepper pibt(map, n);
    std::vector<float> ties(sim.priority(), sim.priority() + n);  // elapsed 0 at reset
    pibt.reset(sim.goals(), 21, ties.data());
    std::vector<int32_t> next(n);
    std::vector<uint8_t> actions(n);
    int compared = 0;
    // A robot PIBT held back restarted its elapsed time there, and one that
    // stalled has a new tie-breaker: both left out.
    std::vector<uint8_t> held(n, 0);
    while (!sim.over()) {
      pibt.step(sim.positions(), sim.goals(), sim.done(), next.data());
      const float* p = sim.priority();
      for (int i = 0; i < n; ++i) held[i] |= pibt.yielding(i) || pibt.tie_redrawn(i) ? 1 : 0;
      for (int i = 0; i < n; ++i) {
        if (sim.done()[i] || held[i]) continue;
        EXPECT_EQ(pibt.tie(i), static_cast<double>(sim.tie(i)));
        for (int j = 0; j < n; ++j) {
          if (j == i || sim.done()[j] || held[j]) continue;
          EXPECT_EQ(pibt.priority(i) > pibt.priority(j), p[i] > p[j])
              << "robots " << i << ", " << j << " at t " << sim.t();
          ++compared;
        }
      }
      for (int i = 0; i < n; ++i)
        actions[i] = static_cast<uint8_t>(action_between(*map, sim.positions()[i], next[i]));
      sim.step(actions.data());
    }
    EXPECT_GT(compared, 0);
  }
}

}  // namespace
}  // namespace gp
