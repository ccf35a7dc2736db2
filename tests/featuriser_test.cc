// Featuriser: every channel and per-robot feature on hand-made maps with the
// values worked out by hand; on random scenes, masks equal the simulator's and
// features equal a recomputation from BFS tables; batching, renumbering
// robots, obstacle cells, the edge index, and no allocation in the steady
// state.

#include "allocation_counter.h"

#include "features/featuriser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "planners/distance_table.h"
#include "test_maps.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

using RobotRow = std::array<float, kNumRobotFeatures>;
using MaskRow = std::array<uint8_t, kNumActions>;

// A scene that owns its arrays.
struct Scene {
  std::vector<int32_t> positions, goals;
  std::vector<uint8_t> done;
  SceneView view() const {
    return SceneView{positions.data(), goals.data(), done.data(),
                     static_cast<int>(positions.size())};
  }
};

// Robots given as {x, y, goal x, goal y, done}.
Scene scene_of(const GridMap& map, const std::vector<std::array<int, 5>>& robots) {
  Scene s;
  for (const auto& r : robots) {
    s.positions.push_back(map.node_at(r[0], r[1]));
    s.goals.push_back(map.node_at(r[2], r[3]));
    s.done.push_back(static_cast<uint8_t>(r[4]));
  }
  return s;
}

FeatureBatch featurise(Featuriser& f, const Scene& s) {
  FeatureBatch out;
  const SceneView v = s.view();
  f.featurise(&v, 1, out);
  return out;
}

float node_at(const FeatureBatch& f, int b, int c, int x, int y) {
  return f.node[((static_cast<size_t>(b) * f.channels + c) * f.height + y) * f.width + x];
}

void expect_features(const FeatureBatch& f, int b, int i, const RobotRow& feat) {
  const size_t row = static_cast<size_t>(b) * f.num_robots + i;
  for (int k = 0; k < kNumRobotFeatures; ++k)
    EXPECT_FLOAT_EQ(f.robot[row * kNumRobotFeatures + k], feat[k])
        << "robot " << i << " [" << k << "]";
}

void expect_robot(const FeatureBatch& f, int b, int i, const RobotRow& feat, const MaskRow& mask) {
  expect_features(f, b, i, feat);
  const size_t row = static_cast<size_t>(b) * f.num_robots + i;
  for (int a = 0; a < kNumActions; ++a)
    EXPECT_EQ(f.action_mask[row * kNumActions + a], mask[a])
        << "robot " << i << " " << action_name(a);
}

// A policy that reads the features: with probability 0.7 a move that shortens
// the robot's distance to its goal (when there is one), otherwise a uniform
// legal action.
void mostly_greedy(const FeatureBatch& f, Rng& rng, std::vector<uint8_t>& actions) {
  actions.resize(static_cast<size_t>(f.num_envs) * f.num_robots);
  for (size_t r = 0; r < actions.size(); ++r) {
    const float* feat = &f.robot[r * kNumRobotFeatures];
    const uint8_t* mask = &f.action_mask[r * kNumActions];
    uint8_t options[kNumActions];
    uint32_t count = 0;
    const bool greedy = rng.uniform() < 0.7;
    for (int a = 0; a < kNumActions; ++a) {
      if (mask[a] && (!greedy || feat[kRobotDistanceDelta + a] < 0))
        options[count++] = static_cast<uint8_t>(a);
    }
    actions[r] = count ? options[rng.below(count)] : uint8_t{kWait};
  }
}

// Channel c of scene 0 as rows of '0'/'1'/'?' (anything else), for
// comparing sparse channels with a drawing.
std::vector<std::string> plane(const FeatureBatch& f, int c) {
  std::vector<std::string> rows(f.height, std::string(f.width, '0'));
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const float v = node_at(f, 0, c, x, y);
      rows[y][x] = v == 0.0f ? '0' : v == 1.0f ? '1' : '?';
    }
  }
  return rows;
}

std::shared_ptr<const GridMap> warehouse(int width, int height, double gaps = 0.0,
                                         int pillars = 0) {
  WarehouseSpec spec;
  spec.width = width;
  spec.height = height;
  spec.shelf_gap_prob = gaps;
  spec.pillars = pillars;
  return std::make_shared<const GridMap>(generate_warehouse(spec));
}

// ---------------------------------------------------------------- hand-made

// "$...."   types  S P I P A   degrees 2 2 3 2 2
// ".@.@."          P # P # P           2 # 2 # 2
// "....."          A P I P A           2 2 3 2 2
TEST(Featuriser, StaticChannelsOfAHandMadeMap) {
  const auto map = test::map_from_rows({"$....", ".@.@.", "....."});
  Featuriser f(map);
  const FeatureBatch out = featurise(f, Scene{});
  ASSERT_EQ(out.node_shape(), (std::array<int64_t, 4>{1, kNumBaseNodeChannels, 3, 5}));
  const std::vector<std::string> types = {"SPIPA", "P#P#P", "APIPA"};
  const std::vector<std::string> degrees = {"22322", "2#2#2", "22322"};
  const std::string type_chars = "APSI";  // in NodeType order
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 5; ++x) {
      SCOPED_TRACE("cell (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      const bool free = types[y][x] != '#';
      EXPECT_EQ(node_at(out, 0, kNodeFree, x, y), free ? 1.0f : 0.0f);
      for (int t = 0; t < kNumNodeTypes; ++t)
        EXPECT_EQ(node_at(out, 0, kNodeTypeBase + t, x, y), types[y][x] == type_chars[t] ? 1 : 0);
      EXPECT_EQ(node_at(out, 0, kNodeDegree, x, y), free ? (degrees[y][x] - '0') / 4.0f : 0.0f);
    }
  }
  for (int c = kNumStaticNodeChannels; c < kNumBaseNodeChannels; ++c)
    EXPECT_EQ(plane(out, c), (std::vector<std::string>{"00000", "00000", "00000"}));
}

TEST(Featuriser, RobotGoalAndDoneChannels) {
  const auto map = test::map_from_rows({"$....", ".@.@.", "....."});
  Featuriser f(map);
  const Scene s = scene_of(*map, {{0, 0, 4, 2, 0}, {2, 2, 2, 2, 1}, {4, 0, 0, 2, 0}});
  const FeatureBatch out = featurise(f, s);
  EXPECT_EQ(plane(out, kNodeRobot), (std::vector<std::string>{"10001", "00000", "00100"}));
  EXPECT_EQ(plane(out, kNodeGoal), (std::vector<std::string>{"00000", "00000", "10101"}));
  EXPECT_EQ(plane(out, kNodeDoneRobot), (std::vector<std::string>{"00000", "00000", "00100"}));
  EXPECT_EQ(out.robot_cell, (std::vector<int64_t>{0, 12, 4}));
  EXPECT_EQ(out.robot_node, (std::vector<int64_t>{0, 10, 4}));
  // Both corner robots are 6 (the diameter) from their goals, either way round.
  EXPECT_EQ(f.max_distance(), 6);
  const float third = 1.0f / 3.0f;
  expect_robot(out, 0, 0, {0.8f, 2 * third, 1, 0, 0, -1, -1, 0, 0, 0, 0}, {1, 0, 1, 1, 0});
  expect_robot(out, 0, 2, {-0.8f, 2 * third, 1, 0, 0, 0, -1, -1, 0, 0.8f, 0}, {1, 0, 0, 1, 1});
}

TEST(Featuriser, RobotOneStepWestOfItsGoal) {
  const auto map = test::map_from_rows({"....."});
  Featuriser f(map);
  EXPECT_EQ(f.max_distance(), 4);
  const FeatureBatch out = featurise(f, scene_of(*map, {{1, 0, 2, 0, 0}}));
  // dx, dy, d/4, deltas {wait, N illegal, E closer, S illegal, W farther}, at goal, x, y
  expect_robot(out, 0, 0, {0.2f, 0, 0.25f, 0, 0, -1, 0, 1, 0, 0.2f, 0}, {1, 0, 1, 0, 1});
}

// ".@."  The goal is two cells east of robot 0 but six steps away, around
// ".@."  the wall; the map's diameter is 6.
// "..."
TEST(Featuriser, DistancesGoAroundWalls) {
  const auto map = test::map_from_rows({".@.", ".@.", "..."});
  Featuriser f(map);
  EXPECT_EQ(f.max_distance(), 6);
  const FeatureBatch out = featurise(f, scene_of(*map, {{0, 0, 2, 0, 0}, {1, 2, 2, 1, 0}}));
  const float third = 1.0f / 3.0f;
  expect_robot(out, 0, 0, {2 * third, 0, 1, 0, 0, 0, -1, 0, 0, 0, 0}, {1, 0, 0, 1, 0});
  expect_robot(out, 0, 1, {third, -third, 2.0f / 6, 0, 0, -1, 0, 1, 0, third, 2 * third},
               {1, 0, 1, 0, 1});
}

TEST(Featuriser, DoneRobotsOnlyWaitAndHaveNoDeltas) {
  const auto map = test::map_from_rows({"....."});
  Featuriser f(map);
  // Robot 0 is done on its goal; robot 1 stands on its goal without being
  // done (a lifelong goal, or a start on the goal): its moves stay legal.
  const FeatureBatch out = featurise(f, scene_of(*map, {{2, 0, 2, 0, 1}, {4, 0, 4, 0, 0}}));
  expect_robot(out, 0, 0, {0, 0, 0, 0, 0, 0, 0, 0, 1, 0.4f, 0}, {1, 0, 0, 0, 0});
  expect_robot(out, 0, 1, {0, 0, 0, 0, 0, 0, 0, 1, 1, 0.8f, 0}, {1, 0, 0, 0, 1});
  EXPECT_EQ(plane(out, kNodeDoneRobot), (std::vector<std::string>{"00100"}));
}

TEST(Featuriser, UnreachableGoalHasDistanceOneAndNoDeltas) {
  const auto map = test::map_from_rows({"..@.."});
  Featuriser f(map);
  EXPECT_EQ(f.max_distance(), 1);
  const FeatureBatch out = featurise(f, scene_of(*map, {{0, 0, 4, 0, 0}}));
  expect_robot(out, 0, 0, {0.8f, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0}, {1, 0, 1, 0, 0});
}

TEST(Featuriser, MaxDistanceFromTheSpec) {
  const auto map = test::map_from_rows({"....."});
  FeatureSpec spec;
  spec.max_distance = 10;
  Featuriser f(map, spec);
  const FeatureBatch out = featurise(f, scene_of(*map, {{0, 0, 3, 0, 0}}));
  EXPECT_FLOAT_EQ(out.robot[kRobotDistance], 0.3f);
  spec.max_distance = -1;
  EXPECT_THROW((Featuriser{map, spec}), std::invalid_argument);
}

TEST(Featuriser, DirectionChannelsMarkEachShorteningMove) {
  const auto map = test::map_from_rows({"...", "...", "..."});
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser f(map, spec);
  ASSERT_EQ(f.num_node_channels(), kNumBaseNodeChannels + kNumDirectionChannels);
  // Robot 0 may go east or south; robot 1 only west; robot 2 is done.
  const FeatureBatch out =
      featurise(f, scene_of(*map, {{0, 0, 2, 2, 0}, {2, 1, 1, 1, 0}, {1, 2, 1, 2, 1}}));
  const auto dir = [&](int action) { return plane(out, kNodeDirectionBase + action - 1); };
  EXPECT_EQ(dir(kNorth), (std::vector<std::string>{"000", "000", "000"}));
  EXPECT_EQ(dir(kEast), (std::vector<std::string>{"100", "000", "000"}));
  EXPECT_EQ(dir(kSouth), (std::vector<std::string>{"100", "000", "000"}));
  EXPECT_EQ(dir(kWest), (std::vector<std::string>{"000", "001", "000"}));
}

// "...."  Robot 0 at (1,0) heads for (3,0); robot 1 is parked on (2,0), in
// "...."  the way. Around it, robot 0 is 4 steps from its goal: south is the
//         way, east runs into the parked robot (+1).
TEST(Featuriser, RouteAroundParkedRobots) {
  const auto map = test::map_from_rows({"....", "...."});
  const Scene scene = scene_of(*map, {{1, 0, 3, 0, 0}, {2, 0, 2, 0, 1}});
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser plain(map, spec);
  spec.route_around_parked = true;
  Featuriser around(map, spec);
  ASSERT_EQ(around.max_distance(), 4);
  const MaskRow mask{1, 0, 1, 1, 1};
  // dx, dy, d/4, deltas {wait, N, E, S, W}, at goal, x, y
  expect_robot(featurise(plain, scene), 0, 0, {0.5f, 0, 0.5f, 0, 0, -1, 1, 1, 0, 0.25f, 0}, mask);
  const FeatureBatch out = featurise(around, scene);
  expect_robot(out, 0, 0, {0.5f, 0, 1, 0, 0, 1, -1, 1, 0, 0.25f, 0}, mask);
  expect_robot(out, 0, 1, {0, 0, 0, 0, 0, 0, 0, 0, 1, 0.5f, 0}, {1, 0, 0, 0, 0});
  EXPECT_EQ(plane(out, kNodeDirectionBase + kEast - 1), (std::vector<std::string>{"0000", "0000"}));
  EXPECT_EQ(plane(out, kNodeDirectionBase + kSouth - 1),
            (std::vector<std::string>{"0100", "0000"}));
  // Once robot 1 is no longer done (a lifelong goal), the direct way is back.
  Scene moving = scene;
  moving.done[1] = 0;
  expect_robot(featurise(around, moving), 0, 0, {0.5f, 0, 0.5f, 0, 0, -1, 1, 1, 0, 0.25f, 0}, mask);
}

// "....."  Parked robot 1 walls robot 0 off from its goal: the map distance.
TEST(Featuriser, WalledOffByParkedRobotsUsesTheMapDistance) {
  const auto map = test::map_from_rows({"....."});
  FeatureSpec spec;
  spec.route_around_parked = true;
  Featuriser f(map, spec);
  const FeatureBatch out = featurise(f, scene_of(*map, {{0, 0, 4, 0, 0}, {2, 0, 2, 0, 1}}));
  expect_robot(out, 0, 0, {0.8f, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0}, {1, 0, 1, 0, 0});
}

// ---------------------------------------------------------------- scale_free, priority

std::shared_ptr<const GridMap> open_floor(int size) {
  return test::map_from_rows(std::vector<std::string>(size, std::string(size, '.')));
}

// A robot 3 cells from its goal in an open area reads the same on a 16x16
// and on a 64x64 floor: its features and every channel around it.
TEST(Featuriser, ScaleFreeFeaturesReadTheSameOnAnyFloorSize) {
  FeatureSpec spec;
  spec.scale_free = true;
  spec.direction_channels = true;
  std::vector<FeatureBatch> out;
  for (const int size : {16, 64}) {
    const auto map = open_floor(size);
    Featuriser f(map, spec);
    EXPECT_EQ(f.max_distance(), 0);
    // Robot 0 at (5, 5) heads for (7, 6); robot 1 rests done on (6, 7).
    out.push_back(featurise(f, scene_of(*map, {{5, 5, 7, 6, 0}, {6, 7, 6, 7, 1}})));
  }
  const float third = 1.0f / 3.0f;  // log1p(3) / log(64) = log 4 / log 64 = 1/3 too
  // dx, dy, distance, deltas {wait, N, E, S, W}, at goal, x, y (0)
  expect_robot(out[0], 0, 0, {2 * third, third, third, 0, 1, -1, -1, 1, 0, 0, 0}, {1, 1, 1, 1, 1});
  expect_robot(out[0], 0, 1, {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0}, {1, 0, 0, 0, 0});
  EXPECT_EQ(std::vector<float>(out[0].robot.begin(), out[0].robot.end()),
            std::vector<float>(out[1].robot.begin(), out[1].robot.end()));
  ASSERT_EQ(out[0].channels, out[1].channels);
  for (int c = 0; c < out[0].channels; ++c)
    for (int y = 2; y <= 9; ++y)
      for (int x = 2; x <= 9; ++x)
        EXPECT_EQ(node_at(out[0], 0, c, x, y), node_at(out[1], 0, c, x, y))
            << "channel " << c << " at " << x << "," << y;
  // Off by default: the same scene reads as before, normalised by the floor.
  const auto map = open_floor(16);
  Featuriser plain(map);
  const FeatureBatch old = featurise(plain, scene_of(*map, {{5, 5, 7, 6, 0}}));
  expect_features(old, 0, 0,
                  {2.0f / 16, 1.0f / 16, 3.0f / 30, 0, 1, -1, -1, 1, 0, 5.0f / 16, 5.0f / 16});
}

TEST(Featuriser, ScaleFreeDistanceIsLogScaledAndZeroWhenUnreachable) {
  FeatureSpec spec;
  spec.scale_free = true;
  const auto line = test::map_from_rows({std::string(70, '.')});
  Featuriser f(line, spec);
  const FeatureBatch far = featurise(f, scene_of(*line, {{0, 0, 63, 0, 0}, {69, 0, 69, 0, 0}}));
  EXPECT_FLOAT_EQ(far.robot[kRobotDistance], 1.0f);  // 63 cells
  EXPECT_FLOAT_EQ(far.robot[kRobotGoalDx], 1.0f);
  EXPECT_EQ(far.robot[kNumRobotFeatures + kRobotDistance], 0.0f);  // on its goal
  const auto walled = test::map_from_rows({"..@.."});
  Featuriser g(walled, spec);
  const FeatureBatch out = featurise(g, scene_of(*walled, {{0, 0, 4, 0, 0}}));
  expect_robot(out, 0, 0, {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, {1, 0, 1, 0, 0});
}

// ".....": robots with priorities 2.5, 0.25 (done) and 7.75.
TEST(Featuriser, PriorityFeatureAndChannelFollowThePriorities) {
  const auto map = test::map_from_rows({".....", "....."});
  for (const bool directions : {false, true}) {
    FeatureSpec spec;
    spec.priority = true;
    spec.direction_channels = directions;
    Featuriser f(map, spec);
    const int channels = kNumBaseNodeChannels + (directions ? kNumDirectionChannels : 0) + 2;
    const int r = kNumRobotFeatures + 2;
    ASSERT_EQ(f.num_node_channels(), channels);
    ASSERT_EQ(f.num_robot_features(), r);
    Scene s = scene_of(*map, {{0, 0, 4, 0, 0}, {2, 1, 2, 1, 1}, {4, 1, 0, 1, 0}});
    const std::vector<float> priority = {2.5f, 0.25f, 7.75f};
    SceneView v = s.view();
    v.priority = priority.data();
    FeatureBatch out;
    f.featurise(&v, 1, out);
    ASSERT_EQ(out.robot_features, r);
    EXPECT_EQ(out.robot_shape(), (std::array<int64_t, 3>{1, 3, r}));
    ASSERT_EQ(out.robot.size(), 3u * r);
    const auto elapsed = [&](int i) { return out.robot[i * r + kRobotElapsed]; };
    const auto tie = [&](int i) { return out.robot[i * r + kRobotTie]; };
    const float whole[] = {2, 0, 7}, frac[] = {0.5f, 0.25f, 0.75f};
    for (int i = 0; i < 3; ++i) {
      EXPECT_FLOAT_EQ(elapsed(i), std::log1p(whole[i]) / std::log(64.0f));
      EXPECT_FLOAT_EQ(tie(i), frac[i]);
    }
    EXPECT_LT(elapsed(1), elapsed(0));
    EXPECT_LT(elapsed(0), elapsed(2));
    // The other features are where they were.
    EXPECT_FLOAT_EQ(out.robot[kRobotGoalDx], 0.8f);
    EXPECT_FLOAT_EQ(out.robot[kRobotAtGoal], 0.0f);
    EXPECT_FLOAT_EQ(out.robot[r + kRobotAtGoal], 1.0f);
    // The last two channels: the values at each robot that is not done.
    const int ce = channels - 2, ct = channels - 1;
    EXPECT_FLOAT_EQ(node_at(out, 0, ce, 0, 0), elapsed(0));
    EXPECT_FLOAT_EQ(node_at(out, 0, ce, 4, 1), elapsed(2));
    EXPECT_FLOAT_EQ(node_at(out, 0, ct, 0, 0), tie(0));
    EXPECT_FLOAT_EQ(node_at(out, 0, ct, 4, 1), tie(2));
    EXPECT_EQ(node_at(out, 0, ce, 2, 1), 0.0f);
    EXPECT_EQ(node_at(out, 0, ct, 2, 1), 0.0f);
    float sum = 0;
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 5; ++x) sum += node_at(out, 0, ct, x, y);
    EXPECT_FLOAT_EQ(sum, tie(0) + tie(2));
    // No priorities given: 0.
    const SceneView none = s.view();
    f.featurise(&none, 1, out);
    EXPECT_EQ(elapsed(2), 0.0f);
    EXPECT_EQ(tie(2), 0.0f);
    EXPECT_EQ(node_at(out, 0, ct, 4, 1), 0.0f);
  }
}

// hold_unsafe_goals: a held robot may not step onto its goal, every other
// move and every feature stay as they were; without the option, or for a
// robot that is not held, the flags change nothing.
TEST(Featuriser, AHeldRobotMayNotStepOntoItsGoal) {
  const auto map = test::map_from_rows({".....", "....."});
  FeatureSpec spec;
  spec.priority = spec.pibt_priority = true;
  // Robot 0 one step west of its goal, robot 1 one step north of its goal.
  Scene s = scene_of(*map, {{1, 0, 2, 0, 0}, {3, 0, 3, 1, 0}});
  const std::vector<uint8_t> held = {1, 0};
  SceneView v = s.view();
  v.held = held.data();
  FeatureBatch plain, masked;
  Featuriser off(map, spec);
  off.featurise(&v, 1, plain);
  spec.hold_unsafe_goals = true;
  Featuriser on(map, spec);
  on.featurise(&v, 1, masked);
  const auto mask = [](const FeatureBatch& b, int i) {
    return MaskRow{b.action_mask[i * kNumActions], b.action_mask[i * kNumActions + 1],
                   b.action_mask[i * kNumActions + 2], b.action_mask[i * kNumActions + 3],
                   b.action_mask[i * kNumActions + 4]};
  };
  EXPECT_EQ(mask(plain, 0), (MaskRow{1, 0, 1, 1, 1}));
  EXPECT_EQ(mask(masked, 0), (MaskRow{1, 0, 0, 1, 1}));  // east, onto its goal, is masked
  EXPECT_EQ(mask(masked, 1), mask(plain, 1));
  EXPECT_EQ(masked.robot, plain.robot);
  EXPECT_EQ(masked.node, plain.node);
  EXPECT_EQ(masked.robot[kRobotDistanceDelta + kEast], -1.0f);
  // The same robot not held, or no flags at all: nothing masked.
  const std::vector<uint8_t> none_held = {0, 0};
  v.held = none_held.data();
  on.featurise(&v, 1, masked);
  EXPECT_EQ(masked.action_mask, plain.action_mask);
  v.held = nullptr;
  on.featurise(&v, 1, masked);
  EXPECT_EQ(masked.action_mask, plain.action_mask);
}

TEST(Featuriser, ThePriorityOfASimulatorIsRead) {
  const auto map = test::map_from_rows({".....", ".....", "....."});
  FeatureSpec spec;
  spec.priority = true;
  Featuriser f(map, spec);
  WarehouseSim sim(map, SimConfig{}, 3, 8);
  sim.reset(Task{{map->node_at(0, 0), map->node_at(4, 0), map->node_at(0, 2)},
                 {map->node_at(4, 2), map->node_at(1, 0), map->node_at(4, 0)}});
  const std::vector<uint8_t> waits(3, kWait);
  sim.step(waits.data());
  sim.step(waits.data());
  FeatureBatch out;
  f.featurise(sim, out);
  const int r = kNumRobotFeatures + 2;
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(sim.priority()[i], 2.0f + sim.tie(i));
    EXPECT_FLOAT_EQ(out.robot[i * r + kRobotElapsed], elapsed_feature(sim.priority()[i]));
    EXPECT_FLOAT_EQ(out.robot[i * r + kRobotTie], sim.tie(i));
  }
  // The order of (elapsed, tie) is the priority order.
  const auto key = [&](int i) {
    return std::pair(out.robot[i * r + kRobotElapsed], out.robot[i * r + kRobotTie]);
  };
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(key(i) < key(j), sim.priority()[i] < sim.priority()[j]);
}

TEST(ParkedDistances, CachesBySetAndGoalAndStaysWithinItsBudget) {
  const auto map = test::map_from_rows({"....", "...."});
  const int a = map->node_at(2, 0), b = map->node_at(1, 1), goal = map->node_at(3, 0);
  ParkedDistances d(map);
  const int32_t ab[] = {a, b}, ba[] = {b, a};
  d.set_parked(ab, 2);
  const int32_t* t = d.to(goal);
  EXPECT_EQ(t[map->node_at(2, 1)], 2);
  EXPECT_EQ(t[map->node_at(0, 0)], kUnreachable);  // the two parked robots cut it off
  EXPECT_EQ(t[a], kUnreachable);
  EXPECT_EQ(t[b], kUnreachable);
  EXPECT_EQ(d.computed(), 1u);
  d.set_parked(ba, 2);  // the same set in another order
  d.to(goal);
  EXPECT_EQ(d.computed(), 1u);
  d.set_parked(ab, 1);  // another set
  EXPECT_EQ(d.to(goal)[map->node_at(1, 0)], 4);
  EXPECT_EQ(d.computed(), 2u);

  // A budget of two tables: the third empties the cache first.
  ParkedDistances small(map, 2 * sizeof(int32_t) * map->num_nodes());
  for (int g = 0; g < map->num_nodes(); ++g) {
    if (g == a) continue;
    small.set_parked(ab, 1);
    small.to(g);
    EXPECT_LE(small.tables(), 2u);
  }
}

TEST(Featuriser, RejectsBadScenes) {
  const auto map = test::map_from_rows({"....."});
  Featuriser f(map);
  FeatureBatch out;
  const Scene one = scene_of(*map, {{0, 0, 1, 0, 0}});
  const Scene two = scene_of(*map, {{0, 0, 1, 0, 0}, {2, 0, 3, 0, 0}});
  const SceneView mixed[2] = {one.view(), two.view()};
  EXPECT_THROW(f.featurise(mixed, 2, out), std::invalid_argument);
  EXPECT_THROW(f.featurise(mixed, 0, out), std::invalid_argument);
  Scene off = one;
  off.goals[0] = 5;
  const SceneView off_view = off.view();
  EXPECT_THROW(f.featurise(&off_view, 1, out), std::out_of_range);
  off.goals[0] = 1;
  off.positions[0] = -1;
  const SceneView neg_view = off.view();
  EXPECT_THROW(f.featurise(&neg_view, 1, out), std::out_of_range);

  const auto other = test::map_from_rows({"...", "..."});
  WarehouseSim sim(other, SimConfig{}, 1, 0);
  sim.reset(Task{{0}, {5}});
  EXPECT_THROW(f.featurise(sim, out), std::invalid_argument);
}

// ---------------------------------------------------------------- map tensors

TEST(MapTensors, EdgeIndexIsSymmetricAndMatchesTheMap) {
  for (const auto& map :
       {warehouse(24, 20, 0.2, 5), test::map_from_rows({"$....", ".@.@.", "....."})}) {
    const MapTensors t(*map);
    ASSERT_EQ(t.edge_index.size(), static_cast<size_t>(2 * t.num_edges));
    std::vector<std::pair<int64_t, int64_t>> expected;
    int64_t degrees = 0;
    for (int v = 0; v < map->num_nodes(); ++v) {
      degrees += map->degree(v);
      for (int a = 1; a < kNumActions; ++a)
        if (map->next(v, a) >= 0) expected.emplace_back(v, map->next(v, a));
    }
    EXPECT_EQ(t.num_edges, degrees);
    std::vector<std::pair<int64_t, int64_t>> edges;
    for (int64_t e = 0; e < t.num_edges; ++e)
      edges.emplace_back(t.edge_index[e], t.edge_index[t.num_edges + e]);
    EXPECT_EQ(edges, expected);  // the documented order, too
    const std::set<std::pair<int64_t, int64_t>> set(edges.begin(), edges.end());
    EXPECT_EQ(set.size(), edges.size());
    for (const auto& [u, v] : edges) EXPECT_TRUE(set.count({v, u})) << u << " -> " << v;
  }
}

TEST(MapTensors, CellOfNodeFreeMaskAndStaticPlanes) {
  const auto map = warehouse(24, 20, 0.2, 5);
  Featuriser f(map);
  const MapTensors& t = f.map_tensors();
  ASSERT_EQ(t.cell_of_node.size(), static_cast<size_t>(map->num_nodes()));
  for (int v = 0; v < map->num_nodes(); ++v) EXPECT_EQ(t.cell_of_node[v], map->cell_of(v));
  for (int y = 0; y < map->height(); ++y) {
    for (int x = 0; x < map->width(); ++x)
      EXPECT_EQ(t.free_mask[y * map->width() + x], map->is_free(x, y) ? 1.0f : 0.0f);
  }
  const FeatureBatch out = featurise(f, Scene{});
  const size_t plane_size = static_cast<size_t>(map->num_cells());
  EXPECT_TRUE(std::equal(t.static_planes.begin(), t.static_planes.end(), out.node.begin()));
  EXPECT_TRUE(std::equal(t.free_mask.begin(), t.free_mask.end(), out.node.begin()));
  EXPECT_EQ(t.static_planes.size(), kNumStaticNodeChannels * plane_size);
}

TEST(MapTensors, Diameter) {
  EXPECT_EQ(map_diameter(*test::map_from_rows({".@.", ".@.", "..."})), 6);
  EXPECT_EQ(map_diameter(*test::map_from_rows({"....."})), 4);
  EXPECT_EQ(map_diameter(*test::map_from_rows({"..@.."})), 1);
  EXPECT_EQ(map_diameter(*test::map_from_rows({".@."})), 0);
}

// ---------------------------------------------------------------- random scenes

// A shard stepped by mostly-greedy robots, so robots block each other and
// many finish. Small enough that episodes end and environments reset.
class RandomScenes : public ::testing::Test {
 protected:
  static constexpr int kEnvs = 4, kRobots = 30;

  RandomScenes()
      : map_(warehouse(26, 20, 0.1, 4)),
        sims_(map_, config(), std::make_unique<RandomTaskSource>(map_, kRobots, 7), kEnvs, 7),
        rng_(11) {
    sims_.reset();
  }

  static SimConfig config() {
    SimConfig c;
    c.max_steps = 60;
    return c;
  }

  const std::vector<int32_t>& table(int goal) {
    auto& t = tables_[goal];
    if (t.empty()) t = bfs_distances(*map_, goal);
    return t;
  }

  void step() {
    driver_.featurise(sims_, driver_batch_);
    mostly_greedy(driver_batch_, rng_, actions_);
    sims_.step(actions_.data());
  }

  std::shared_ptr<const GridMap> map_;
  VecSim sims_;
  Rng rng_;
  Featuriser driver_{map_};
  FeatureBatch driver_batch_;
  std::vector<uint8_t> actions_;
  std::map<int, std::vector<int32_t>> tables_;
};

TEST_F(RandomScenes, MasksAndRobotFeaturesMatchTheSimulator) {
  Featuriser f(map_);
  FeatureBatch out;
  std::vector<uint8_t> masks(kEnvs * kRobots * kNumActions);
  const float w = static_cast<float>(map_->width()), h = static_cast<float>(map_->height());
  int done_seen = 0;
  for (int s = 0; s < 150 && !HasFailure(); ++s, step()) {
    f.featurise(sims_, out);
    sims_.action_masks(masks.data());
    ASSERT_EQ(out.action_mask, masks) << "step " << s;
    for (int k = 0; k < kEnvs; ++k) {
      SCOPED_TRACE("step " + std::to_string(s) + " env " + std::to_string(k));
      const WarehouseSim& env = sims_.env(k);
      for (int i = 0; i < kRobots; ++i) {
        const int p = env.positions()[i], g = env.goals()[i];
        const bool done = env.done()[i] != 0;
        done_seen += done;
        const std::vector<int32_t>& d = table(g);
        RobotRow want{};
        want[kRobotGoalDx] = (map_->x_of(g) - map_->x_of(p)) / w;
        want[kRobotGoalDy] = (map_->y_of(g) - map_->y_of(p)) / h;
        want[kRobotDistance] = static_cast<float>(d[p]) / static_cast<float>(f.max_distance());
        for (int a = 1; a < kNumActions; ++a) {
          const int u = map_->next(p, a);
          if (!done && u >= 0) want[kRobotDistanceDelta + a] = static_cast<float>(d[u] - d[p]);
        }
        want[kRobotAtGoal] = p == g ? 1.0f : 0.0f;
        want[kRobotX] = map_->x_of(p) / w;
        want[kRobotY] = map_->y_of(p) / h;
        expect_features(out, k, i, want);
        EXPECT_EQ(out.robot_node[k * kRobots + i], p);
        EXPECT_EQ(out.robot_cell[k * kRobots + i], map_->y_of(p) * map_->width() + map_->x_of(p));
      }
    }
  }
  EXPECT_GT(done_seen, 0);
}

TEST_F(RandomScenes, DynamicNodeChannelsMatchTheSimulator) {
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser f(map_, spec);
  FeatureBatch out;
  for (int s = 0; s < 100 && !HasFailure(); ++s, step()) {
    f.featurise(sims_, out);
    for (int k = 0; k < kEnvs; ++k) {
      SCOPED_TRACE("step " + std::to_string(s) + " env " + std::to_string(k));
      const WarehouseSim& env = sims_.env(k);
      const std::set<int> goals(env.goals(), env.goals() + kRobots);
      for (int v = 0; v < map_->num_nodes(); ++v) {
        const int x = map_->x_of(v), y = map_->y_of(v), i = env.robot_at(v);
        const bool moving = i >= 0 && !env.done()[i];
        EXPECT_EQ(node_at(out, k, kNodeRobot, x, y), i >= 0 ? 1 : 0);
        EXPECT_EQ(node_at(out, k, kNodeGoal, x, y), goals.count(v) ? 1 : 0);
        EXPECT_EQ(node_at(out, k, kNodeDoneRobot, x, y), i >= 0 && env.done()[i] ? 1 : 0);
        for (int a = 1; a < kNumActions; ++a) {
          const int u = map_->next(v, a);
          const bool shorter =
              moving && u >= 0 && table(env.goals()[i])[u] < table(env.goals()[i])[v];
          EXPECT_EQ(node_at(out, k, kNodeDirectionBase + a - 1, x, y), shorter ? 1 : 0);
        }
      }
    }
  }
}

TEST_F(RandomScenes, ABatchEqualsEachSceneAlone) {
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser f(map_, spec);
  FeatureBatch batch, single;
  for (int s = 0; s < 40; ++s) step();
  f.featurise(sims_, batch);
  ASSERT_EQ(batch.num_envs, kEnvs);
  const size_t node_block = batch.node.size() / kEnvs, robot_block = batch.robot.size() / kEnvs;
  const auto slice_equal = [](const auto& whole, size_t block, int k, const auto& part) {
    return std::equal(part.begin(), part.end(), whole.begin() + block * k);
  };
  for (int k = 0; k < kEnvs; ++k) {
    f.featurise(sims_.env(k), single);
    ASSERT_EQ(single.num_envs, 1);
    EXPECT_TRUE(slice_equal(batch.node, node_block, k, single.node)) << "env " << k;
    EXPECT_TRUE(slice_equal(batch.robot, robot_block, k, single.robot)) << "env " << k;
    EXPECT_TRUE(slice_equal(batch.robot_cell, kRobots, k, single.robot_cell)) << "env " << k;
    EXPECT_TRUE(slice_equal(batch.robot_node, kRobots, k, single.robot_node)) << "env " << k;
    EXPECT_TRUE(slice_equal(batch.action_mask, kRobots * kNumActions, k, single.action_mask));
  }
}

TEST_F(RandomScenes, RenumberingRobotsPermutesRobotRowsOnly) {
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser f(map_, spec);
  for (int s = 0; s < 40; ++s) step();
  const WarehouseSim& env = sims_.env(0);
  Scene original{{env.positions(), env.positions() + kRobots},
                 {env.goals(), env.goals() + kRobots},
                 {env.done(), env.done() + kRobots}};
  std::vector<int> perm(kRobots);
  for (int i = 0; i < kRobots; ++i) perm[i] = i;
  for (int i = kRobots - 1; i > 0; --i)
    std::swap(perm[i], perm[rng_.below(static_cast<uint32_t>(i + 1))]);
  Scene renumbered;  // robot i of `renumbered` is robot perm[i] of `original`
  for (int i = 0; i < kRobots; ++i) {
    renumbered.positions.push_back(original.positions[perm[i]]);
    renumbered.goals.push_back(original.goals[perm[i]]);
    renumbered.done.push_back(original.done[perm[i]]);
  }
  const FeatureBatch a = featurise(f, original), b = featurise(f, renumbered);
  EXPECT_EQ(a.node, b.node);
  for (int i = 0; i < kRobots; ++i) {
    const int j = perm[i];
    EXPECT_TRUE(std::equal(b.robot.begin() + i * kNumRobotFeatures,
                           b.robot.begin() + (i + 1) * kNumRobotFeatures,
                           a.robot.begin() + j * kNumRobotFeatures));
    EXPECT_TRUE(std::equal(b.action_mask.begin() + i * kNumActions,
                           b.action_mask.begin() + (i + 1) * kNumActions,
                           a.action_mask.begin() + j * kNumActions));
    EXPECT_EQ(b.robot_cell[i], a.robot_cell[j]);
    EXPECT_EQ(b.robot_node[i], a.robot_node[j]);
  }
}

TEST_F(RandomScenes, ObstacleCellsAreZeroInEveryChannel) {
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser f(map_, spec);
  FeatureBatch out;
  int obstacles = 0;
  for (int s = 0; s < 30; ++s) {
    f.featurise(sims_, out);
    for (int k = 0; k < kEnvs; ++k) {
      for (int c = 0; c < out.channels; ++c) {
        for (int y = 0; y < map_->height(); ++y) {
          for (int x = 0; x < map_->width(); ++x) {
            if (map_->is_free(x, y)) continue;
            ++obstacles;
            ASSERT_EQ(node_at(out, k, c, x, y), 0.0f)
                << "channel " << c << " (" << x << ", " << y << ")";
          }
        }
      }
    }
    step();
  }
  EXPECT_GT(obstacles, 0);
}

// ---------------------------------------------------------------- allocation

TEST(Featuriser, NoAllocationInTheSteadyState) {
  const auto map = warehouse(40, 40);
  SimConfig cfg;
  cfg.max_steps = 1000;  // no episode ends (and no new goals appear) in the loop
  VecSim sims(map, cfg, std::make_unique<RandomTaskSource>(map, 30, 3), 8, 3, false);
  sims.reset();
  FeatureSpec spec;
  spec.direction_channels = true;
  Featuriser f(map, spec);
  FeatureBatch batch = f.make_batch(8, 30), single;
  f.featurise(sims, batch);  // first sight of the goals: their tables
  f.featurise(sims.env(0), single);
  const float* node = batch.node.data();
  const float* robot = batch.robot.data();
  Rng rng(5);
  std::vector<uint8_t> actions;
  long during = 0;
  for (int s = 0; s < 50; ++s) {
    mostly_greedy(batch, rng, actions);
    sims.step(actions.data());
    during += test::allocations_during([&] {
      f.featurise(sims, batch);
      f.featurise(sims.env(s % 8), single);
    });
  }
  EXPECT_EQ(during, 0);
  EXPECT_EQ(batch.node.data(), node);
  EXPECT_EQ(batch.robot.data(), robot);

  // Lifelong goals keep changing; with every table cached up front there is
  // still nothing to allocate.
  const auto small = warehouse(20, 20);
  cfg.lifelong_goals = true;
  VecSim lifelong(small, cfg, std::make_unique<RandomTaskSource>(small, 20, 4), 2, 4, false);
  lifelong.reset();
  Featuriser g(small);
  g.cache_all_goals();
  g.featurise(lifelong, batch);
  during = 0;
  for (int s = 0; s < 100; ++s) {
    mostly_greedy(batch, rng, actions);
    lifelong.step(actions.data());
    during += test::allocations_during([&] { g.featurise(lifelong, batch); });
  }
  EXPECT_EQ(during, 0);
  EXPECT_GT(lifelong.env(0).metrics().goals_reached + lifelong.env(1).metrics().goals_reached, 0);
}

}  // namespace
}  // namespace gp
