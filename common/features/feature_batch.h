#pragma once
// What the featuriser writes: one FeatureBatch per batch of B scenes (an
// environment shard, or a learner minibatch) with N robots each. Every buffer
// is contiguous, row-major and sized by the shape accessors below, so a model
// can wrap it as a tensor without a copy (torch::from_blob(data, shape)).
// Indices: b = scene, i = robot, c = channel, (x, y) = cell (x = column,
// y = row, as in GridMap), cell = y * W + x.
//
//   node         float32 [B, C, H, W]  node features on the dense grid; every
//                                      channel is 0 on obstacle cells
//   robot        float32 [B, N, R]     per-robot features, R = robot_features
//                                      (kNumRobotFeatures, + 2 with
//                                      FeatureSpec::priority)
//   robot_cell   int64   [B, N]        cell of robot i: y * W + x
//   robot_node   int64   [B, N]        node id of robot i (GridMap numbering)
//   action_mask  uint8   [B, N, 5]     1 where the action is legal
//
// Node channels (C = kNumBaseNodeChannels, + kNumDirectionChannels with
// FeatureSpec::direction_channels, + 2 with FeatureSpec::priority):
//   kNodeFree            1 on free cells
//   kNodeAisle..kNodeIntersection   node type one-hot (kNodeTypeBase + NodeType)
//   kNodeDegree          free neighbours / 4
//   kNodeRobot           1 where a robot stands
//   kNodeGoal            1 on every robot's goal (done robots' too)
//   kNodeDoneRobot       1 where a done robot rests on its goal
//   kNodeDirectionBase + (a - 1), a = N, E, S, W (optional): 1 at the cell of
//                        each robot that is not done, for each move a that is
//                        legal and shortens its BFS distance to its goal
//   elapsed, tie (optional, the last two channels): at the cell of each
//                        robot that is not done, its kRobotElapsed and
//                        kRobotTie features
//
// Robot features (R = kNumRobotFeatures, + 2 with FeatureSpec::priority), for
// robot i at (x, y) with goal
// (gx, gy) and BFS distance d from its cell to its goal (with
// FeatureSpec::route_around_parked, around the robots parked on their goals:
// a move onto a parked robot then reads +1):
//   kRobotGoalDx, kRobotGoalDy   (gx - x) / W, (gy - y) / H
//   kRobotDistance               d / max_distance (1 when the goal is unreachable)
//   kRobotDistanceDelta + a      for a = wait, N, E, S, W: d(next(a)) - d, that
//                                is -1, 0 or +1; 0 wherever the action is masked
//                                (illegal, or any move of a done robot) and
//                                when the goal is unreachable
//   kRobotAtGoal                 1 if the robot is done or on its goal
//   kRobotX, kRobotY             x / W, y / H
//   kRobotElapsed, kRobotTie     (optional) elapsed_feature(p), tie_feature(p),
//                                p = the robot's PIBT priority
//                                (WarehouseSim::priority; 0 without)
//
// With FeatureSpec::scale_free nothing depends on the floor's size:
//   kRobotGoalDx, kRobotGoalDy   (gx - x, gy - y) / max(1, |gx - x| + |gy - y|),
//                                a unit L1 direction (0, 0 on the goal)
//   kRobotDistance               distance_transform(d) = log1p(d) / log(64)
//                                (1 at 63 cells, smoothly above); 0 when the goal
//                                is unreachable (with kRobotAtGoal 0 that reads
//                                only then; the deltas are 0 too)
//   kRobotX, kRobotY             0 (no absolute position; R keeps its size)
//
// The action mask follows WarehouseSim::action_mask: wait is always legal, a
// move is legal when it stays on the map and off obstacles, and a done robot
// may only wait. With FeatureSpec::hold_unsafe_goals a robot held back from
// its goal may not step onto it either (its distance deltas do not change).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp {

// Node channels.
inline constexpr int kNodeFree = 0;
inline constexpr int kNodeTypeBase = 1;  // + static_cast<int>(NodeType)
inline constexpr int kNodeAisle = 1;
inline constexpr int kNodePick = 2;
inline constexpr int kNodeStation = 3;
inline constexpr int kNodeIntersection = 4;
inline constexpr int kNodeDegree = 5;
inline constexpr int kNumStaticNodeChannels = 6;  // channels that depend on the map only
inline constexpr int kNodeRobot = 6;
inline constexpr int kNodeGoal = 7;
inline constexpr int kNodeDoneRobot = 8;
inline constexpr int kNumBaseNodeChannels = 9;
inline constexpr int kNodeDirectionBase = 9;  // + (action - 1), optional
inline constexpr int kNumDirectionChannels = 4;

static_assert(kNodeAisle == kNodeTypeBase + static_cast<int>(NodeType::kAisle));
static_assert(kNodePick == kNodeTypeBase + static_cast<int>(NodeType::kPick));
static_assert(kNodeStation == kNodeTypeBase + static_cast<int>(NodeType::kStation));
static_assert(kNodeIntersection == kNodeTypeBase + static_cast<int>(NodeType::kIntersection));
static_assert(kNodeDegree == kNodeTypeBase + kNumNodeTypes);

// Robot features.
inline constexpr int kRobotGoalDx = 0;
inline constexpr int kRobotGoalDy = 1;
inline constexpr int kRobotDistance = 2;
inline constexpr int kRobotDistanceDelta = 3;  // + action, kNumActions entries
inline constexpr int kRobotAtGoal = kRobotDistanceDelta + kNumActions;
inline constexpr int kRobotX = kRobotAtGoal + 1;
inline constexpr int kRobotY = kRobotX + 1;
inline constexpr int kNumRobotFeatures = kRobotY + 1;  // without the optional ones
// FeatureSpec::priority only: the two priority features.
inline constexpr int kRobotElapsed = kNumRobotFeatures;
inline constexpr int kRobotTie = kRobotElapsed + 1;
inline constexpr int kNumPriorityFeatures = 2;

// log1p(d) / log(64): the scale-free distance feature.
inline float distance_transform(float d) { return std::log1p(d) / std::log(64.0f); }
// The priority features of PIBT priority p = elapsed + tie (elapsed a whole
// number of steps, tie in [0, 1)): log1p(elapsed) / log(64) - 0 for a fresh
// robot, about 1 after 63 steps and 1.5 after 500, whatever the floor - and
// the tie itself, kept apart so that it does not fade as elapsed grows (in
// one-shot episodes every robot still out has the same elapsed, and the
// tie alone orders them). Robots compare by (elapsed, tie), as PIBT does.
inline float elapsed_feature(float p) { return std::log1p(std::floor(p)) / std::log(64.0f); }
inline float tie_feature(float p) { return p - std::floor(p); }

struct FeatureBatch {
  int num_envs = 0;                        // B
  int num_robots = 0;                      // N
  int channels = 0;                        // C
  int height = 0;                          // H
  int width = 0;                           // W
  int robot_features = kNumRobotFeatures;  // R

  std::vector<float> node;
  std::vector<float> robot;
  std::vector<int64_t> robot_cell;
  std::vector<int64_t> robot_node;
  std::vector<uint8_t> action_mask;

  std::array<int64_t, 4> node_shape() const { return {num_envs, channels, height, width}; }
  std::array<int64_t, 3> robot_shape() const { return {num_envs, num_robots, robot_features}; }
  std::array<int64_t, 2> robot_index_shape() const { return {num_envs, num_robots}; }
  std::array<int64_t, 3> mask_shape() const { return {num_envs, num_robots, kNumActions}; }

  // Sizes every buffer for the given shape. Buffers only grow, so with the
  // same (or a smaller) shape nothing is allocated and data pointers stay put.
  void resize(int envs, int robots, int node_channels, int h, int w,
              int robot_width = kNumRobotFeatures) {
    num_envs = envs;
    robot_features = robot_width;
    num_robots = robots;
    channels = node_channels;
    height = h;
    width = w;
    const size_t bn = static_cast<size_t>(envs) * static_cast<size_t>(robots);
    node.resize(static_cast<size_t>(envs) * static_cast<size_t>(node_channels) *
                static_cast<size_t>(h) * static_cast<size_t>(w));
    robot.resize(bn * static_cast<size_t>(robot_width));
    robot_cell.resize(bn);
    robot_node.resize(bn);
    action_mask.resize(bn * kNumActions);
  }
};

}  // namespace gp
