#include "features/featuriser.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

namespace gp {

std::optional<FeatureConflict> feature_conflict(const FeatureSpec& spec) {
  if (spec.pibt_priority && !spec.priority)
    return FeatureConflict{"pibt_priority",
                           "needs features.priority: it says where the priority inputs come from"};
  if (spec.hold_unsafe_goals && !spec.pibt_priority)
    return FeatureConflict{"hold_unsafe_goals",
                           "needs features.pibt_priority: the PIBT expert run alongside the robots "
                           "says which are held back"};
  const std::pair<const char*, int> hold_limits[] = {
      {"hold_patience", spec.hold_patience}, {"hold_protected_stall", spec.hold_protected_stall}};
  for (const auto& [field, value] : hold_limits) {
    if (value < 0) return FeatureConflict{field, "must be 0 or more, got " + std::to_string(value)};
    if (value > 0 && !spec.hold_unsafe_goals)
      return FeatureConflict{
          field, "needs features.hold_unsafe_goals: it limits how long robots are held"};
  }
  if (spec.hold_release_in_the_way && spec.hold_patience == 0 && spec.hold_protected_stall == 0)
    return FeatureConflict{"hold_release_in_the_way",
                           "needs features.hold_patience or features.hold_protected_stall: it says "
                           "which holds those limits let go"};
  if (spec.hold_release_when_trapped && spec.hold_patience == 0 && spec.hold_protected_stall == 0)
    return FeatureConflict{"hold_release_when_trapped",
                           "needs features.hold_patience or features.hold_protected_stall: it says "
                           "which holds those limits let go"};
  if (spec.hold_joint_arrivals && !spec.hold_unsafe_goals)
    return FeatureConflict{"hold_joint_arrivals",
                           "needs features.hold_unsafe_goals: it extends the goal rule's holds to "
                           "robots arriving together"};
  return std::nullopt;
}

Featuriser::Featuriser(std::shared_ptr<const GridMap> map, FeatureSpec spec)
    : map_(std::move(map)),
      spec_(spec),
      tensors_(*map_),
      channels_(gp::num_node_channels(spec)),
      robot_features_(gp::num_robot_features(spec)),
      max_distance_(spec.max_distance),
      cache_(map_),
      table_of_goal_(static_cast<size_t>(map_->num_nodes()), nullptr),
      parked_(map_) {
  if (spec.max_distance < 0) {
    throw std::invalid_argument("FeatureSpec: max_distance must be >= 0, got " +
                                std::to_string(spec.max_distance));
  }
  if (spec.scale_free) {
    max_distance_ = 0;  // not used: skip the diameter
  } else if (max_distance_ == 0) {
    max_distance_ = std::max(1, map_diameter(*map_));
  }
  scene_template_.assign(static_cast<size_t>(channels_) * map_->num_cells(), 0.0f);
  std::copy(tensors_.static_planes.begin(), tensors_.static_planes.end(), scene_template_.begin());
}

FeatureBatch Featuriser::make_batch(int num_envs, int num_robots) const {
  FeatureBatch batch;
  batch.resize(num_envs, num_robots, channels_, map_->height(), map_->width(), robot_features_);
  return batch;
}

void Featuriser::cache_all_goals() {
  for (int g = 0; g < map_->num_nodes(); ++g) distances_to(g);
}

const int32_t* Featuriser::distances_to(int goal) {
  const int32_t*& table = table_of_goal_[goal];
  if (!table) table = cache_.to(goal).data();
  return table;
}

void Featuriser::check_map(const GridMap& other) const {
  if (other.width() != map_->width() || other.height() != map_->height() ||
      other.num_nodes() != map_->num_nodes()) {
    throw std::invalid_argument("Featuriser: the simulator's map (" + other.name() +
                                ") is not the featuriser's (" + map_->name() + ")");
  }
}

void Featuriser::featurise(const SceneView* scenes, int num_scenes, FeatureBatch& out) {
  if (num_scenes < 1) throw std::invalid_argument("Featuriser: need at least one scene");
  const int n = scenes[0].num_robots;
  for (int b = 0; b < num_scenes; ++b) {
    if (scenes[b].num_robots != n) {
      throw std::invalid_argument("Featuriser: scene " + std::to_string(b) + " has " +
                                  std::to_string(scenes[b].num_robots) + " robots, scene 0 has " +
                                  std::to_string(n));
    }
  }
  out.resize(num_scenes, n, channels_, map_->height(), map_->width(), robot_features_);
  for (int b = 0; b < num_scenes; ++b) featurise_scene(scenes[b], b, out);
}

void Featuriser::featurise(const VecSim& sims, FeatureBatch& out) {
  scenes_.resize(static_cast<size_t>(sims.num_envs()));
  for (int k = 0; k < sims.num_envs(); ++k) {
    const WarehouseSim& env = sims.env(k);
    check_map(env.map());
    scenes_[k] =
        SceneView{env.positions(), env.goals(), env.done(), env.num_robots(), env.priority()};
  }
  featurise(scenes_.data(), sims.num_envs(), out);
}

void Featuriser::featurise(const WarehouseSim& sim, FeatureBatch& out,
                           const int32_t* const* around_parked, const float* priority,
                           const uint8_t* held) {
  check_map(sim.map());
  const SceneView scene{sim.positions(),
                        sim.goals(),
                        sim.done(),
                        sim.num_robots(),
                        priority ? priority : sim.priority(),
                        around_parked,
                        held};
  featurise(&scene, 1, out);
}

void Featuriser::featurise_scene(const SceneView& scene, int b, FeatureBatch& out) {
  const size_t hw = static_cast<size_t>(map_->num_cells());
  float* node = out.node.data() + static_cast<size_t>(b) * channels_ * hw;
  std::copy(scene_template_.begin(), scene_template_.end(), node);
  float* direction = spec_.direction_channels ? node + kNodeDirectionBase * hw : nullptr;
  // The elapsed and tie planes, the last two channels.
  float* priority_plane = spec_.priority ? node + (channels_ - kNumPriorityFeatures) * hw : nullptr;
  const int num_nodes = map_->num_nodes();
  bool any_parked = false;
  if (spec_.route_around_parked && scene.done) {
    // The last scene's marks go first, also when that scene threw midway.
    if (!parked_mask_.empty())
      for (const int u : parked_nodes_) parked_mask_[u] = 0;
    parked_nodes_.clear();
    for (int i = 0; i < scene.num_robots; ++i) {
      const int pos = scene.positions[i];
      if (scene.done[i] && pos >= 0 && pos < num_nodes) parked_nodes_.push_back(pos);
    }
    any_parked = !parked_nodes_.empty();
    if (any_parked && scene.around_parked) {
      parked_mask_.resize(static_cast<size_t>(num_nodes));
      for (const int u : parked_nodes_) parked_mask_[u] = 1;
    } else if (any_parked) {
      parked_.set_parked(parked_nodes_.data(), static_cast<int>(parked_nodes_.size()));
    }
  }
  for (int i = 0; i < scene.num_robots; ++i) {
    const int pos = scene.positions[i], goal = scene.goals[i];
    if (pos < 0 || pos >= num_nodes || goal < 0 || goal >= num_nodes) {
      throw std::out_of_range("Featuriser: scene " + std::to_string(b) + " robot " +
                              std::to_string(i) + ": position " + std::to_string(pos) +
                              " or goal " + std::to_string(goal) + " is not a node (0.." +
                              std::to_string(num_nodes - 1) + ")");
    }
    const bool done = scene.done && scene.done[i];
    const size_t cell = static_cast<size_t>(map_->cell_of(pos));
    node[kNodeRobot * hw + cell] = 1.0f;
    node[kNodeGoal * hw + map_->cell_of(goal)] = 1.0f;
    if (done) node[kNodeDoneRobot * hw + cell] = 1.0f;
    const size_t row = static_cast<size_t>(b) * scene.num_robots + i;
    out.robot_cell[row] = static_cast<int64_t>(cell);
    out.robot_node[row] = pos;
    const float priority = priority_plane && scene.priority ? scene.priority[i] : 0.0f;
    float* feat = &out.robot[row * static_cast<size_t>(robot_features_)];
    bool lent = false;
    const int32_t* dist = robot_distances(scene, i, any_parked, &lent);
    const bool held = spec_.hold_unsafe_goals && scene.held && scene.held[i];
    write_robot(pos, dist, lent ? parked_mask_.data() : nullptr, goal, done, held, priority, feat,
                &out.action_mask[row * kNumActions], direction ? direction + cell : nullptr);
    if (priority_plane && !done) {
      priority_plane[cell] = feat[kRobotElapsed];
      priority_plane[hw + cell] = feat[kRobotTie];
    }
  }
}

const int32_t* Featuriser::robot_distances(const SceneView& scene, int i, bool any_parked,
                                           bool* lent) {
  const int pos = scene.positions[i], goal = scene.goals[i];
  const int32_t* plain = distances_to(goal);
  if (!any_parked || scene.done[i]) return plain;
  const int32_t* around = scene.around_parked ? scene.around_parked[i] : parked_.to(goal);
  if (around[pos] == kUnreachable) return plain;  // walled off: the map distance
  *lent = scene.around_parked != nullptr;
  return around;
}

// `direction` points at the robot's cell in the first direction channel. A
// move onto a node `dist` does not reach (a parked robot's) counts as a step
// away, +1.
void Featuriser::write_robot(int pos, const int32_t* dist, const uint8_t* closed, int goal,
                             bool done, bool held, float priority, float* feat, uint8_t* mask,
                             float* direction) {
  const GridMap& m = *map_;
  const float w = static_cast<float>(m.width()), h = static_cast<float>(m.height());
  const int x = m.x_of(pos), y = m.y_of(pos);
  const int dx = m.x_of(goal) - x, dy = m.y_of(goal) - y;
  const int32_t d = dist[pos];
  const bool reachable = d != kUnreachable;
  feat[kRobotAtGoal] = done || pos == goal ? 1.0f : 0.0f;
  if (spec_.scale_free) {
    const float l1 = static_cast<float>(std::max(1, std::abs(dx) + std::abs(dy)));
    feat[kRobotGoalDx] = static_cast<float>(dx) / l1;
    feat[kRobotGoalDy] = static_cast<float>(dy) / l1;
    feat[kRobotX] = feat[kRobotY] = 0.0f;
    feat[kRobotDistance] = reachable ? distance_transform(static_cast<float>(d)) : 0.0f;
  } else {
    feat[kRobotGoalDx] = static_cast<float>(dx) / w;
    feat[kRobotGoalDy] = static_cast<float>(dy) / h;
    feat[kRobotX] = static_cast<float>(x) / w;
    feat[kRobotY] = static_cast<float>(y) / h;
    feat[kRobotDistance] =
        reachable ? static_cast<float>(d) / static_cast<float>(max_distance_) : 1.0f;
  }
  if (spec_.priority) {
    feat[kRobotElapsed] = elapsed_feature(std::max(0.0f, priority));
    feat[kRobotTie] = tie_feature(std::max(0.0f, priority));
  }
  const int32_t* next = m.next_table() + static_cast<size_t>(pos) * kNumActions;
  const size_t hw = static_cast<size_t>(m.num_cells());
  mask[kWait] = 1;
  feat[kRobotDistanceDelta + kWait] = 0.0f;
  for (int a = 1; a < kNumActions; ++a) {
    const int u = next[a];
    const bool legal = !done && u >= 0;
    const bool open = legal && dist[u] != kUnreachable && !(closed && closed[u]);
    const int32_t delta = legal && reachable ? (open ? dist[u] - d : 1) : 0;
    mask[a] = legal && !(held && u == goal) ? 1 : 0;
    feat[kRobotDistanceDelta + a] = static_cast<float>(delta);
    if (direction && delta < 0) direction[(a - 1) * hw] = 1.0f;
  }
}

}  // namespace gp
