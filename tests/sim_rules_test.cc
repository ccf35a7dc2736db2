// One test per rule of the simulator (docs/design.md, "The simulator's rules").

#include <gtest/gtest.h>

#include <cstdlib>

#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "util/rng.h"

namespace gp {
namespace {

struct Robot {
  int sx, sy, gx, gy;
};

class SimRules : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& rows, const std::vector<Robot>& robots,
             SimConfig cfg = SimConfig{}) {
    map_ = test::map_from_rows(rows);
    Task task;
    for (const Robot& r : robots) {
      task.starts.push_back(map_->node_at(r.sx, r.sy));
      task.goals.push_back(map_->node_at(r.gx, r.gy));
    }
    sim_ = std::make_unique<WarehouseSim>(map_, cfg, static_cast<int>(robots.size()), 1);
    sim_->reset(task);
  }
  void step(std::vector<uint8_t> actions) { sim_->step(actions.data()); }
  std::pair<int, int> at(int robot) const {
    const int v = sim_->positions()[robot];
    return {map_->x_of(v), map_->y_of(v)};
  }
  std::shared_ptr<const GridMap> map_;
  std::unique_ptr<WarehouseSim> sim_;
};

using P = std::pair<int, int>;

TEST_F(SimRules, HeadOnSwapInACorridorIsAnEdgeConflictNeitherMoves) {
  start({"....."}, {{1, 0, 4, 0}, {2, 0, 0, 0}});
  step({kEast, kWest});
  EXPECT_EQ(at(0), P(1, 0));
  EXPECT_EQ(at(1), P(2, 0));
  EXPECT_EQ(sim_->metrics().edge_collisions, 1);
  EXPECT_EQ(sim_->metrics().vertex_collisions, 0);
}

TEST_F(SimRules, HeadOnIntoTheSameCellIsAVertexConflictNeitherMoves) {
  start({"....."}, {{1, 0, 4, 0}, {3, 0, 0, 0}});
  step({kEast, kWest});
  EXPECT_EQ(at(0), P(1, 0));
  EXPECT_EQ(at(1), P(3, 0));
  EXPECT_EQ(sim_->metrics().vertex_collisions, 1);
  EXPECT_EQ(sim_->metrics().edge_collisions, 0);
}

TEST_F(SimRules, ThreeRobotsContendingForACellAllStayAndCountTwo) {
  start({"@.@", "...", "@@@"}, {{0, 1, 2, 1}, {1, 0, 0, 1}, {2, 1, 1, 0}});
  step({kEast, kSouth, kWest});
  EXPECT_EQ(at(0), P(0, 1));
  EXPECT_EQ(at(1), P(1, 0));
  EXPECT_EQ(at(2), P(2, 1));
  EXPECT_EQ(sim_->robot_at(map_->node_at(1, 1)), -1);
  EXPECT_EQ(sim_->metrics().vertex_collisions, 2);  // three intend one cell: 3 - 1
}

TEST_F(SimRules, AChainFollowsIntoVacatedCells) {
  start({"......"}, {{0, 0, 5, 0}, {1, 0, 4, 0}, {2, 0, 3, 0}});
  step({kEast, kEast, kEast});
  EXPECT_EQ(at(0), P(1, 0));
  EXPECT_EQ(at(1), P(2, 0));
  EXPECT_EQ(at(2), P(3, 0));
  EXPECT_EQ(sim_->metrics().collisions(), 0);
}

TEST_F(SimRules, AChainBehindAWaitingRobotStaysAndOnlyTheAttemptCounts) {
  start({"......"}, {{0, 0, 5, 0}, {1, 0, 4, 0}, {2, 0, 3, 0}});
  step({kEast, kEast, kWait});
  EXPECT_EQ(at(0), P(0, 0));
  EXPECT_EQ(at(1), P(1, 0));
  EXPECT_EQ(at(2), P(2, 0));
  // Robot 1 tried to enter the waiting robot's cell; robot 0 only followed.
  EXPECT_EQ(sim_->metrics().vertex_collisions, 1);
  EXPECT_EQ(sim_->metrics().edge_collisions, 0);
}

TEST_F(SimRules, CascadeBehindAConflictIsNotCountedAgain) {
  start({"......"}, {{0, 0, 5, 0}, {1, 0, 4, 0}, {3, 0, 0, 0}});
  step({kEast, kEast, kWest});  // 1 and 2 both want (2,0); 0 follows 1
  EXPECT_EQ(at(0), P(0, 0));
  EXPECT_EQ(at(1), P(1, 0));
  EXPECT_EQ(at(2), P(3, 0));
  EXPECT_EQ(sim_->metrics().vertex_collisions, 1);
  EXPECT_EQ(sim_->metrics().edge_collisions, 0);
}

TEST_F(SimRules, ARotatingCycleOfFourMoves) {
  start({"..", ".."}, {{0, 0, 1, 1}, {1, 0, 0, 1}, {1, 1, 0, 0}, {0, 1, 1, 0}});
  step({kEast, kSouth, kWest, kNorth});
  EXPECT_EQ(at(0), P(1, 0));
  EXPECT_EQ(at(1), P(1, 1));
  EXPECT_EQ(at(2), P(0, 1));
  EXPECT_EQ(at(3), P(0, 0));
  EXPECT_EQ(sim_->metrics().collisions(), 0);
}

TEST_F(SimRules, AMoveIntoARobotThatStaysIsBlockedAndCounted) {
  start({"...."}, {{0, 0, 3, 0}, {1, 0, 1, 0}});  // robot 1 starts on its goal: done
  EXPECT_TRUE(sim_->done()[1]);
  step({kEast, kWest});  // robot 1's action is ignored: it stays on its goal
  EXPECT_EQ(at(0), P(0, 0));
  EXPECT_EQ(at(1), P(1, 0));
  EXPECT_EQ(sim_->metrics().vertex_collisions, 1);
}

TEST_F(SimRules, IllegalMovesAreExecutedAsWaitAndCountedApartFromCollisions) {
  start({".@.", "..."}, {{0, 0, 2, 1}});
  uint8_t mask[kNumActions];
  sim_->action_mask(mask);
  EXPECT_EQ(std::vector<uint8_t>(mask, mask + kNumActions), (std::vector<uint8_t>{1, 0, 0, 1, 0}));
  step({kNorth});
  step({kEast});
  EXPECT_EQ(at(0), P(0, 0));
  EXPECT_EQ(sim_->metrics().illegal_actions, 2);
  EXPECT_EQ(sim_->metrics().collisions(), 0);
}

TEST_F(SimRules, ARobotOnItsGoalIsDoneStaysAndMayOnlyWait) {
  start({"...."}, {{0, 0, 1, 0}, {3, 0, 0, 0}});
  step({kEast, kWait});
  EXPECT_TRUE(sim_->done()[0]);
  uint8_t mask[2 * kNumActions];
  sim_->action_mask(mask);
  EXPECT_EQ(std::vector<uint8_t>(mask, mask + kNumActions), (std::vector<uint8_t>{1, 0, 0, 0, 0}));
  step({kEast, kWest});
  EXPECT_EQ(at(0), P(1, 0));
  EXPECT_EQ(at(1), P(2, 0));
}

TEST_F(SimRules, UnderTheStandardRuleARobotMayLeaveItsGoalAndItsLastArrivalCounts) {
  SimConfig cfg;
  cfg.goal_rule = GoalRule::kStandard;
  cfg.reward = {-0.1f, 2.0f, -1.0f};
  // Robot 1 starts on its goal above the pocket and steps aside for robot 0.
  start({".....", "@@.@@"}, {{0, 0, 4, 0}, {2, 0, 2, 0}}, cfg);
  EXPECT_FALSE(sim_->done()[1]);
  uint8_t mask[2 * kNumActions];
  sim_->action_mask(mask);
  EXPECT_EQ(std::vector<uint8_t>(mask + kNumActions, mask + 2 * kNumActions),
            (std::vector<uint8_t>{1, 0, 1, 1, 1}));
  step({kEast, kSouth});  // 1 leaves its goal: it pays the goal back
  EXPECT_EQ(at(1), P(2, 1));
  EXPECT_FLOAT_EQ(sim_->rewards()[1], -2.0f - 0.1f);
  step({kEast, kWait});
  step({kEast, kWait});
  step({kEast, kNorth});  // 0 arrives at t=4, 1 comes back at t=4
  EXPECT_FLOAT_EQ(sim_->rewards()[1], 2.0f);
  ASSERT_TRUE(sim_->over());
  const EpisodeMetrics& m = sim_->metrics();
  EXPECT_EQ(m.arrived, 2);
  EXPECT_EQ(m.makespan, 4);
  EXPECT_EQ(m.sum_of_costs, 4 + 4);
  EXPECT_EQ(m.collisions(), 0);
}

TEST_F(SimRules, UnderTheStandardRuleTheEpisodeEndsOnlyWhenAllAreOnTheirGoalsAtOnce) {
  SimConfig cfg;
  cfg.goal_rule = GoalRule::kStandard;
  cfg.max_steps = 3;
  start({"....."}, {{0, 0, 1, 0}, {4, 0, 3, 0}}, cfg);
  step({kEast, kWait});  // 0 arrives at t=1 ...
  step({kEast, kWait});  // ... and leaves again
  EXPECT_FALSE(sim_->over());
  step({kWait, kWest});  // 1 arrives at t=3 with 0 off its goal: the limit
  ASSERT_TRUE(sim_->over());
  const EpisodeMetrics& m = sim_->metrics();
  EXPECT_EQ(m.arrived, 1);
  EXPECT_EQ(m.makespan, 3);
  EXPECT_EQ(m.sum_of_costs, 3 + 3);
}

TEST_F(SimRules, MetricsOfAnEpisodeEveryRobotFinishes) {
  start({"....."}, {{0, 0, 2, 0}, {4, 0, 3, 0}});
  step({kEast, kWest});  // robot 1 arrives at t=1
  step({kEast, kWait});  // robot 0 arrives at t=2
  ASSERT_TRUE(sim_->over());
  const EpisodeMetrics& m = sim_->metrics();
  EXPECT_EQ(m.arrived, 2);
  EXPECT_TRUE(m.all_arrived());
  EXPECT_EQ(m.makespan, 2);
  EXPECT_EQ(m.sum_of_costs, 3);
  EXPECT_DOUBLE_EQ(m.avg_path_length(), 1.5);
  EXPECT_DOUBLE_EQ(m.success_rate(), 100.0);
  EXPECT_THROW(step({kWait, kWait}), std::logic_error);
}

TEST_F(SimRules, TimeLimitEndsTheEpisodeAndChargesTheLimit) {
  SimConfig cfg;
  cfg.max_steps = 3;
  start({"......"}, {{0, 0, 5, 0}, {2, 0, 3, 0}}, cfg);
  step({kWait, kEast});  // robot 1 arrives at t=1
  step({kEast, kWait});
  EXPECT_FALSE(sim_->over());
  step({kEast, kWait});
  ASSERT_TRUE(sim_->over());
  const EpisodeMetrics& m = sim_->metrics();
  EXPECT_EQ(m.steps, 3);
  EXPECT_EQ(m.arrived, 1);
  EXPECT_EQ(m.makespan, 3);
  EXPECT_EQ(m.sum_of_costs, 1 + 3);
  EXPECT_DOUBLE_EQ(m.avg_path_length(), 1.0);
  EXPECT_DOUBLE_EQ(m.success_rate(), 50.0);
}

TEST_F(SimRules, RobotsWalledOffByParkedRobotsAreCountedAtTheEnd) {
  // Robot 0 parks between robot 1 and its goal: robot 1 is walled off for
  // good. Robot 2 only waited; robot 1 (not done) on its goal does not wall
  // it off.
  SimConfig cfg;
  cfg.max_steps = 3;
  const std::vector<Robot> robots = {{1, 0, 2, 0}, {4, 0, 0, 0}, {5, 0, 3, 0}};
  start({"......"}, robots, cfg);
  step({kEast, kWest, kWait});  // robot 0 parks on (2, 0); robot 1 to (3, 0)
  step({kWait, kWait, kWait});
  step({kWait, kWait, kWait});
  ASSERT_TRUE(sim_->over());
  EXPECT_EQ(sim_->metrics().arrived, 1);
  EXPECT_EQ(sim_->metrics().walled_off, 1);

  // Under the standard rule nobody parks for good.
  cfg.goal_rule = GoalRule::kStandard;
  start({"......"}, robots, cfg);
  step({kEast, kWest, kWait});
  step({kWait, kWait, kWait});
  step({kWait, kWait, kWait});
  ASSERT_TRUE(sim_->over());
  EXPECT_EQ(sim_->metrics().walled_off, 0);
}

TEST_F(SimRules, RewardsFollowTheWeights) {
  SimConfig cfg;
  cfg.reward = {-0.1f, 2.0f, -1.0f};
  start({"....."}, {{0, 0, 1, 0}, {2, 0, 4, 0}, {3, 0, 0, 0}}, cfg);
  step({kEast, kEast, kWest});  // 0 arrives; 1 and 2 swap
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 2.0f);
  EXPECT_FLOAT_EQ(sim_->rewards()[1], -1.0f - 0.1f);
  EXPECT_FLOAT_EQ(sim_->rewards()[2], -1.0f - 0.1f);
  EXPECT_EQ(sim_->last_step_collisions(), 1);
}

TEST_F(SimRules, ProgressShapingPaysForShortestPathProgress) {
  SimConfig cfg;
  cfg.reward = {0.0f, 1.0f, 0.0f, 0.25f};
  // Both robots must go round the pillar; each goal is 4 steps away.
  start({"...", ".@.", "..."}, {{0, 1, 2, 1}, {1, 2, 1, 0}}, cfg);
  step({kNorth, kWait});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.25f);  // 4 -> 3
  EXPECT_FLOAT_EQ(sim_->rewards()[1], 0.0f);   // waiting earns nothing
  step({kSouth, kEast});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], -0.25f);  // 3 -> 4: a step away
  EXPECT_FLOAT_EQ(sim_->rewards()[1], 0.25f);   // 4 -> 3 round the east side
  step({kSouth, kWest});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.25f);   // (0,2) is 3 from (2,1)
  EXPECT_FLOAT_EQ(sim_->rewards()[1], -0.25f);  // back to 4
  step({kEast, kWest});                         // a swap: neither moves
  EXPECT_EQ(sim_->last_step_collisions(), 1);
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.0f);
  EXPECT_FLOAT_EQ(sim_->rewards()[1], 0.0f);
}

TEST_F(SimRules, ProgressShapingSumsToTheStartDistanceAndFollowsNewGoals) {
  SimConfig cfg;
  cfg.reward = {0.0f, 1.0f, 0.0f, 0.5f};
  cfg.lifelong_goals = true;
  start({"......"}, {{0, 0, 3, 0}}, cfg);
  float total = 0.0f;
  for (int k = 0; k < 3; ++k) {
    step({kEast});
    total += sim_->rewards()[0];
  }
  EXPECT_FLOAT_EQ(total, 3 * 0.5f + 1.0f);
  // The table follows the new goal: a step toward it earns +w.
  const int x = at(0).first, gx = map_->x_of(sim_->goals()[0]);
  ASSERT_NE(x, gx);
  step({gx > x ? kEast : kWest});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.5f + (std::abs(gx - x) == 1 ? 1.0f : 0.0f));
}

// "...."  Robot 1 parks on (2,0) in the first step, in robot 0's direct
// "...."  way; from then on robot 0's progress is measured around it.
TEST_F(SimRules, ProgressAroundParkedRobotsPaysTheDetour) {
  SimConfig cfg;
  cfg.reward = {0.0f, 1.0f, 0.0f, 0.25f, true};
  start({"....", "...."}, {{1, 0, 3, 0}, {2, 1, 2, 0}}, cfg);
  step({kWait, kNorth});
  EXPECT_TRUE(sim_->done()[1]);
  const std::vector<uint8_t> detour{kSouth, kEast, kEast, kNorth};
  float total = 0.0f;
  for (uint8_t a : detour) {
    step({a, kWait});
    total += sim_->rewards()[0];
    if (a != kNorth) {
      EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.25f);  // 4 -> 3 -> 2 -> 1
    }
  }
  EXPECT_TRUE(sim_->over());
  EXPECT_FLOAT_EQ(total, 4 * 0.25f + 1.0f);

  // The plain distance charges the first step of the detour as a step away.
  cfg.reward.progress_around_parked = false;
  start({"....", "...."}, {{1, 0, 3, 0}, {2, 1, 2, 0}}, cfg);
  step({kWait, kNorth});
  step({kSouth, kWait});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], -0.25f);
}

TEST_F(SimRules, ProgressAroundParkedRobotsFallsBackWhenWalledOff) {
  SimConfig cfg;
  cfg.reward = {0.0f, 1.0f, 0.0f, 0.25f, true};
  // Robot 1 starts on its goal, so it is parked from the start.
  start({"....."}, {{0, 0, 4, 0}, {2, 0, 2, 0}}, cfg);
  step({kEast, kWait});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.25f);  // the map distance, 4 -> 3
}

TEST_F(SimRules, AnArrivalThatWallsRobotsOffIsChargedForEach) {
  SimConfig cfg;
  cfg.reward = {0.0f, 1.0f, 0.0f, 0.0f, false, -0.75f};
  // A corridor: robot 2 parks on x = 2, between robots 0 and 1 (x = 1 and 0)
  // and their goals (x = 5 and 4). Robot 3 parks on x = 6 a step later,
  // walling no one more.
  start({"......."}, {{1, 0, 5, 0}, {0, 0, 4, 0}, {3, 0, 2, 0}, {4, 0, 6, 0}}, cfg);
  step({kWait, kWait, kWest, kEast});
  EXPECT_FLOAT_EQ(sim_->rewards()[2], 1.0f - 2 * 0.75f);
  EXPECT_FLOAT_EQ(sim_->rewards()[3], 0.0f);
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.0f);
  EXPECT_FLOAT_EQ(sim_->rewards()[1], 0.0f);
  // The walls already charged are not charged again.
  step({kWait, kWait, kWait, kEast});
  EXPECT_EQ(at(3), P(6, 0));
  EXPECT_FLOAT_EQ(sim_->rewards()[3], 1.0f);
}

TEST_F(SimRules, RobotsArrivingTogetherShareTheWallCharge) {
  SimConfig cfg;
  cfg.reward = {0.0f, 1.0f, 0.0f, 0.0f, false, -1.0f};
  // Robots 0 and 1 park on x = 1 and x = 3 in one step; robot 2, on x = 2,
  // is shut in between them, away from its goal on x = 4.
  start({"....."}, {{0, 0, 1, 0}, {4, 0, 3, 0}, {2, 0, 4, 0}}, cfg);
  step({kEast, kWest, kWait});
  EXPECT_FLOAT_EQ(sim_->rewards()[0], 0.5f);
  EXPECT_FLOAT_EQ(sim_->rewards()[1], 0.5f);
}

TEST_F(SimRules, WallsAreNotChargedUnderTheStandardRuleNorInLifelongMode) {
  for (const bool lifelong : {false, true}) {
    SimConfig cfg;
    cfg.reward = {0.0f, 1.0f, 0.0f, 0.0f, false, -1.0f};
    cfg.goal_rule = lifelong ? GoalRule::kStay : GoalRule::kStandard;
    cfg.lifelong_goals = lifelong;
    start({"....."}, {{0, 0, 4, 0}, {1, 0, 2, 0}}, cfg);
    step({kWait, kEast});
    EXPECT_FLOAT_EQ(sim_->rewards()[1], 1.0f) << "lifelong " << lifelong;
  }
}

TEST_F(SimRules, LifelongGoalsGiveANewGoalOnArrival) {
  SimConfig cfg;
  cfg.lifelong_goals = true;
  cfg.max_steps = 2;
  start({"....", "...."}, {{0, 0, 1, 0}, {3, 1, 2, 1}}, cfg);
  step({kEast, kWest});
  EXPECT_FALSE(sim_->over());
  EXPECT_EQ(sim_->metrics().goals_reached, 2);
  EXPECT_FALSE(sim_->done()[0]);
  EXPECT_NE(sim_->goals()[0], sim_->positions()[0]);
  EXPECT_NE(sim_->goals()[0], sim_->goals()[1]);
  step({kWait, kWait});
  EXPECT_TRUE(sim_->over());
}

// PIBT's priority (planners/pibt.h): steps since the last goal plus a
// per-episode tie-breaker in [0, 1).
TEST_F(SimRules, PriorityCountsStepsOffTheGoalPlusATieBreaker) {
  // Robot 0 arrives after two steps, robot 1 after one, robot 2 never.
  start({".....", "....."}, {{0, 0, 2, 0}, {4, 0, 3, 0}, {0, 1, 4, 1}});
  const auto elapsed = [&](int i) { return sim_->priority()[i] - sim_->tie(i); };
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(sim_->tie(i), 0.0f);
    EXPECT_LT(sim_->tie(i), 1.0f);
    EXPECT_EQ(sim_->priority()[i], sim_->tie(i)) << "elapsed is 0 at reset";
  }
  step({kEast, kWest, kWait});
  EXPECT_EQ(sim_->elapsed(0), 1);
  EXPECT_EQ(sim_->elapsed(1), 0);  // arrived: done, stays at 0
  EXPECT_EQ(sim_->elapsed(2), 1);  // waiting off its goal counts too
  EXPECT_FLOAT_EQ(elapsed(0), 1.0f);
  step({kEast, kWait, kEast});
  EXPECT_EQ(sim_->elapsed(0), 0);
  EXPECT_EQ(sim_->elapsed(1), 0);
  EXPECT_EQ(sim_->elapsed(2), 2);
  step({kWait, kWait, kEast});
  EXPECT_EQ(sim_->elapsed(0), 0);
  EXPECT_EQ(sim_->elapsed(2), 3);
  EXPECT_FLOAT_EQ(sim_->priority()[2], 3.0f + sim_->tie(2));
  // The ties hold for the episode; the next reset draws new ones and zeroes
  // elapsed.
  const float tie2 = sim_->tie(2);
  step({kWait, kWait, kWait});
  EXPECT_EQ(sim_->tie(2), tie2);
  Task task{{map_->node_at(0, 0), map_->node_at(4, 0), map_->node_at(0, 1)},
            {map_->node_at(2, 0), map_->node_at(3, 0), map_->node_at(4, 1)}};
  sim_->reset(task);
  EXPECT_EQ(sim_->elapsed(2), 0);
  EXPECT_NE(sim_->tie(2), tie2);
}

TEST_F(SimRules, PriorityTiesAreReproducibleFromTheSeed) {
  const auto map = test::map_from_rows({"........"});
  Task task{{0, 1, 2, 3}, {7, 6, 5, 4}};
  WarehouseSim a(map, SimConfig{}, 4, 42), b(map, SimConfig{}, 4, 42), c(map, SimConfig{}, 4, 43);
  for (int episode = 0; episode < 3; ++episode) {
    a.reset(task);
    b.reset(task);
    c.reset(task);
    bool differs = false;
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(a.tie(i), b.tie(i));
      differs |= a.tie(i) != c.tie(i);
      // The documented draw: Rng(derive_seed(seed, kTieStream)), (next() >> 40) * 2^-24.
    }
    EXPECT_TRUE(differs);
  }
  Rng rng(derive_seed(42, WarehouseSim::kTieStream));
  WarehouseSim d(map, SimConfig{}, 4, 42);
  d.reset(task);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(d.tie(i), static_cast<float>(rng.next() >> 40) * 0x1.0p-24f);
}

TEST_F(SimRules, LifelongPriorityRestartsOnEachNewGoal) {
  SimConfig cfg;
  cfg.lifelong_goals = true;
  cfg.max_steps = 10;
  start({"....", "...."}, {{0, 0, 1, 0}, {3, 1, 0, 1}}, cfg);
  step({kEast, kWest});
  EXPECT_EQ(sim_->elapsed(0), 0);  // reached: a new goal, from 0
  EXPECT_EQ(sim_->elapsed(1), 1);
  step({kWait, kWait});
  EXPECT_EQ(sim_->elapsed(0), 1);
  EXPECT_EQ(sim_->elapsed(1), 2);
  EXPECT_FLOAT_EQ(sim_->priority()[1], 2.0f + sim_->tie(1));
}

TEST_F(SimRules, RejectsBadTasksAndActions) {
  start({"...."}, {{0, 0, 3, 0}, {1, 0, 2, 0}});
  Task shared{{0, 0}, {2, 3}};
  EXPECT_THROW(sim_->reset(shared), std::invalid_argument);
  Task off{{0, 99}, {2, 3}};
  EXPECT_THROW(sim_->reset(off), std::invalid_argument);
  Task same_goal{{0, 1}, {3, 3}};
  EXPECT_THROW(sim_->reset(same_goal), std::invalid_argument);
  Task good{{0, 1}, {3, 2}};
  sim_->reset(good);
  EXPECT_THROW(step({7, 0}), std::out_of_range);
}

}  // namespace
}  // namespace gp
