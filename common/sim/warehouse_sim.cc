#include "sim/warehouse_sim.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "warehouse/bfs.h"

namespace gp {

WarehouseSim::WarehouseSim(std::shared_ptr<const GridMap> map, SimConfig config, int num_robots,
                           uint64_t seed)
    : map_(std::move(map)),
      config_(config),
      n_(num_robots),
      rng_(seed),
      tie_rng_(derive_seed(seed, kTieStream)) {
  if (n_ < 1) throw std::invalid_argument("WarehouseSim: need at least 1 robot");
  if (n_ > map_->num_nodes())
    throw std::invalid_argument("WarehouseSim: more robots than free cells");
  if (config_.max_steps < 1) throw std::invalid_argument("WarehouseSim: max_steps must be >= 1");
  for (auto* v : {&pos_, &goal_, &target_, &arrival_step_, &moves_}) v->assign(n_, 0);
  done_.assign(n_, 0);
  on_goal_.assign(n_, 0);
  stays_.assign(n_, 0);
  blocked_.assign(n_, 0);
  reward_.assign(n_, 0.0f);
  elapsed_.assign(n_, 0);
  tie_.assign(n_, 0.0f);
  priority_.assign(n_, 0.0f);
  worklist_.assign(n_, 0);
  occ_.assign(map_->num_nodes(), -1);
  intended_.assign(map_->num_nodes(), 0);
  claimant_.assign(map_->num_nodes(), -1);
  is_goal_.assign(map_->num_nodes(), 0);
  if (shaping()) {
    dist_.assign(size_t(n_) * map_->num_nodes(), kUnreachable);
    bfs_queue_.reserve(map_->num_nodes());
  }
  if (around_parked()) parked_.assign(map_->num_nodes(), 0);
  piece_.assign(map_->num_nodes(), -1);
  bfs_queue_.reserve(map_->num_nodes());
  if (config_.lifelong_goals)
    goals_ = std::make_unique<GoalDispatcher>(map_, config_.lifelong_tasks, n_);
}

void WarehouseSim::refresh_distances(int robot) {
  if (!shaping()) return;
  int32_t* d = distances_of(robot);
  const bool parked = around_parked() && remaining_ < n_;
  bfs_distances_into(*map_, goal_[robot], d, bfs_queue_, parked ? parked_.data() : nullptr);
  // Walled off from its goal by parked robots: the map distance.
  if (parked && d[pos_[robot]] == kUnreachable)
    bfs_distances_into(*map_, goal_[robot], d, bfs_queue_);
}

void WarehouseSim::reset(const Task& task, uint64_t episode) {
  if (task.num_robots() != n_ || static_cast<int>(task.goals.size()) != n_) {
    throw std::invalid_argument("WarehouseSim::reset: task has " +
                                std::to_string(task.num_robots()) + " robots, simulator " +
                                std::to_string(n_));
  }
  std::fill(occ_.begin(), occ_.end(), -1);
  std::fill(is_goal_.begin(), is_goal_.end(), 0);
  std::fill(parked_.begin(), parked_.end(), 0);
  const bool own_goals = goals_ && goals_->chooses_first_goals();
  for (int i = 0; i < n_; ++i) {
    const int s = task.starts[i], g = task.goals[i];
    if (s < 0 || s >= map_->num_nodes() || g < 0 || g >= map_->num_nodes()) {
      throw std::invalid_argument("WarehouseSim::reset: robot " + std::to_string(i) +
                                  " has a node off the map");
    }
    if (occ_[s] >= 0) {
      throw std::invalid_argument("WarehouseSim::reset: robots " + std::to_string(occ_[s]) +
                                  " and " + std::to_string(i) + " share a start");
    }
    if (is_goal_[g] && !own_goals) {
      throw std::invalid_argument("WarehouseSim::reset: robot " + std::to_string(i) +
                                  " shares its goal with another robot");
    }
    occ_[s] = i;
    is_goal_[g] = 1;
    pos_[i] = s;
    goal_[i] = g;
  }
  if (goals_) goals_->reset(pos_.data(), goal_.data(), rng_);
  t_ = 0;
  over_ = false;
  last_collisions_ = 0;
  std::fill(blocked_.begin(), blocked_.end(), 0);
  metrics_ = EpisodeMetrics{};
  metrics_.episode = episode;
  metrics_.robots = n_;
  metrics_.max_steps = config_.max_steps;
  remaining_ = n_;
  std::fill(done_.begin(), done_.end(), 0);
  std::fill(moves_.begin(), moves_.end(), 0);
  std::fill(arrival_step_.begin(), arrival_step_.end(), 0);
  assigned_step_.assign(n_, 0);
  std::fill(elapsed_.begin(), elapsed_.end(), 0);
  for (int i = 0; i < n_; ++i) on_goal_[i] = pos_[i] == goal_[i];
  for (int i = 0; i < n_; ++i) tie_[i] = static_cast<float>(tie_rng_.next() >> 40) * 0x1.0p-24f;
  for (int i = 0; i < n_; ++i) {
    if (pos_[i] == goal_[i] && !idle(i)) finish_arrival(i);
  }
  update_priority();
  for (int i = 0; i < n_; ++i) refresh_distances(i);
  walled_ = charges_walls() && remaining_ < n_ ? count_walled_off() : 0;
  if (remaining_ == 0 && !config_.lifelong_goals) {
    over_ = true;
    finalise_metrics();
  }
}

void WarehouseSim::update_priority() {
  for (int i = 0; i < n_; ++i) priority_[i] = static_cast<float>(elapsed_[i]) + tie_[i];
}

void WarehouseSim::finish_arrival(int robot) {
  arrival_step_[robot] = t_;
  elapsed_[robot] = 0;
  if (standard() && !config_.lifelong_goals) {
    --remaining_;  // on its goal, free to leave again
  } else if (config_.lifelong_goals) {
    // A next goal on the robot's own cell is reached at once.
    do {
      ++metrics_.goals_reached;
      metrics_.service_times.push_back(t_ - assigned_step_[robot]);
      assigned_step_[robot] = t_;
      goal_[robot] = goals_->next_goal(robot, pos_[robot], rng_);
    } while (goal_[robot] == pos_[robot] && !goals_->idle(robot));
    metrics_.tasks_finished = goals_->tasks_finished();
    refresh_distances(robot);
  } else {
    done_[robot] = 1;
    --remaining_;
    if (around_parked()) parked_[pos_[robot]] = 1;
  }
}

void WarehouseSim::step(const uint8_t* actions) {
  if (over_) throw std::logic_error("WarehouseSim::step: the episode is over; call reset()");
  const int32_t* next = map_->next_table();
  int illegal = 0;
  // Intended targets.
  for (int i = 0; i < n_; ++i) {
    const uint8_t a = done_[i] ? uint8_t{kWait} : actions[i];
    if (a >= kNumActions) {
      for (int k = 0; k < i; ++k) intended_[target_[k]] = 0;  // leave the state as it was
      throw std::out_of_range("WarehouseSim::step: robot " + std::to_string(i) + " action " +
                              std::to_string(a) + " is not in 0..4");
    }
    int target = next[pos_[i] * kNumActions + a];
    if (target < 0) {
      ++illegal;
      target = pos_[i];
    }
    target_[i] = target;
    ++intended_[target];
    claimant_[target] = i;
    reward_[i] = 0.0f;
  }
  // Conflicts among intentions.
  int vertex = 0, edge = 0;
  for (int i = 0; i < n_; ++i) {
    const int target = target_[i];
    const bool moving = target != pos_[i];
    bool blocked = false;
    if (intended_[target] > 1) {
      vertex += claimant_[target] == i ? 0 : 1;  // (robots on the node) - 1 per node
      blocked = moving;
    }
    if (moving) {
      const int j = occ_[target];
      if (j >= 0 && target_[j] == pos_[i]) {
        blocked = true;
        if (i < j) ++edge;
      }
    }
    if (blocked) reward_[i] += config_.reward.collision;
    blocked_[i] = blocked;
    stays_[i] = !moving || blocked;
  }
  // Cascade: whoever targets the node of a robot that stays, stays too.
  int top = 0;
  for (int i = 0; i < n_; ++i) {
    if (stays_[i]) worklist_[top++] = i;
  }
  while (top > 0) {
    const int j = worklist_[--top];
    const int v = pos_[j];
    if (intended_[v] == 1) {
      const int k = claimant_[v];
      if (!stays_[k]) {
        stays_[k] = 1;
        worklist_[top++] = k;
      }
    }
  }
  // Move.
  for (int i = 0; i < n_; ++i) {
    intended_[target_[i]] = 0;
    if (!stays_[i]) occ_[pos_[i]] = -1;
  }
  ++t_;
  for (int i = 0; i < n_; ++i) {
    if (!stays_[i]) {
      if (shaping()) {
        const int32_t* d = distances_of(i);
        const int32_t before = d[pos_[i]], after = d[target_[i]];
        if (before != kUnreachable && after != kUnreachable) {
          reward_[i] += config_.reward.progress * static_cast<float>(before - after);
        }
      }
      pos_[i] = target_[i];
      occ_[pos_[i]] = i;
      ++moves_[i];
    }
  }
  // Arrivals and rewards.
  const int remaining_before = remaining_;
  for (int i = 0; i < n_; ++i) {
    if (done_[i] || idle(i)) continue;
    const bool on_goal = pos_[i] == goal_[i];
    if (standard() && !config_.lifelong_goals) {
      const bool was_on_goal = on_goal_[i] != 0;
      on_goal_[i] = on_goal;
      if (on_goal && !was_on_goal) {
        reward_[i] += config_.reward.goal;
        finish_arrival(i);
      } else if (!on_goal) {
        if (was_on_goal) {
          reward_[i] -= config_.reward.goal;
          ++remaining_;
        }
        reward_[i] += config_.reward.step;
        ++elapsed_[i];
      }
      continue;
    }
    if (on_goal) {
      reward_[i] += config_.reward.goal;
      finish_arrival(i);
    } else {
      reward_[i] += config_.reward.step;
      ++elapsed_[i];
    }
  }
  if (charges_walls() && remaining_ < remaining_before && remaining_ > 0) charge_walls();
  update_priority();
  // New parked robots change the others' routes; this step's progress was
  // measured on the old tables, the next one on the new.
  if (around_parked() && remaining_ < remaining_before && remaining_ > 0) {
    for (int i = 0; i < n_; ++i) {
      if (!done_[i]) refresh_distances(i);
    }
  }
  last_collisions_ = vertex + edge;
  metrics_.vertex_collisions += vertex;
  metrics_.edge_collisions += edge;
  metrics_.illegal_actions += illegal;
  metrics_.steps = t_;
  if ((remaining_ == 0 && !config_.lifelong_goals) || t_ >= config_.max_steps) {
    over_ = true;
    finalise_metrics();
  }
}

void WarehouseSim::action_mask(uint8_t* out) const {
  const int32_t* next = map_->next_table();
  for (int i = 0; i < n_; ++i) {
    const int32_t* row = next + pos_[i] * kNumActions;
    uint8_t* m = out + i * kNumActions;
    m[kWait] = 1;
    for (int a = 1; a < kNumActions; ++a) m[a] = !done_[i] && row[a] >= 0;
  }
}

void WarehouseSim::finalise_metrics() {
  EpisodeMetrics& m = metrics_;
  m.steps = t_;
  m.arrived = 0;
  m.makespan = 0;
  m.sum_of_costs = 0;
  m.moves_of_arrived = 0;
  for (int i = 0; i < n_; ++i) {
    const bool arrived = config_.lifelong_goals || standard() ? pos_[i] == goal_[i] : done_[i] != 0;
    if (arrived) {
      ++m.arrived;
      m.makespan = std::max(m.makespan, arrival_step_[i]);
      m.sum_of_costs += arrival_step_[i];
      m.moves_of_arrived += moves_[i];
    } else {
      m.sum_of_costs += config_.max_steps;
    }
  }
  if (m.arrived < n_) m.makespan = config_.max_steps;
  m.walled_off = config_.lifelong_goals || standard() || m.arrived == n_ ? 0 : count_walled_off();
}

// The robots this step's arrivals (those done at step t_) walled off: parked robots never move
// again, so a robot walled off stays so, and the count only grows.
void WarehouseSim::charge_walls() {
  const int walled = count_walled_off();
  if (walled <= walled_) return;
  int parkers = 0;
  for (int i = 0; i < n_; ++i) parkers += done_[i] && arrival_step_[i] == t_;
  const float share = config_.reward.wall * static_cast<float>(walled - walled_) / parkers;
  for (int i = 0; i < n_; ++i) {
    if (done_[i] && arrival_step_[i] == t_) reward_[i] += share;
  }
  walled_ = walled;
}

// Components of the floor without the done robots' nodes, then the robots
// not done whose node and goal lie in different ones.
int WarehouseSim::count_walled_off() {
  const int nodes = map_->num_nodes();
  const int32_t* next = map_->next_table();
  std::fill(piece_.begin(), piece_.end(), -2);  // -2: not labelled yet
  for (int i = 0; i < n_; ++i)
    if (done_[i]) piece_[pos_[i]] = -1;
  int32_t pieces = 0;
  for (int s = 0; s < nodes; ++s) {
    if (piece_[s] != -2) continue;
    bfs_queue_.clear();
    bfs_queue_.push_back(s);
    piece_[s] = pieces;
    for (size_t head = 0; head < bfs_queue_.size(); ++head) {
      const int v = bfs_queue_[head];
      for (int a = 1; a < kNumActions; ++a) {
        const int u = next[v * kNumActions + a];
        if (u < 0 || piece_[u] != -2) continue;
        piece_[u] = pieces;
        bfs_queue_.push_back(u);
      }
    }
    ++pieces;
  }
  int walled = 0;
  for (int i = 0; i < n_; ++i)
    if (!done_[i] && piece_[pos_[i]] != piece_[goal_[i]]) ++walled;
  return walled;
}

}  // namespace gp
