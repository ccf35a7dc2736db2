#include "planners/pibt.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace gp {

PibtStepper::PibtStepper(std::shared_ptr<const GridMap> map, int num_robots)
    : map_(std::move(map)), n_(num_robots), cache_(map_) {
  if (n_ < 0) throw std::invalid_argument("PibtStepper: negative number of robots");
  goal_.assign(n_, -1);
  dist_.assign(n_, nullptr);
  detour_.resize(n_);
  stranded_.assign(n_, 0);
  elapsed_.assign(n_, 0);
  tie_.assign(n_, 0.0);
  priority_.assign(n_, 0.0);
  order_.reserve(n_);
  occ_now_.assign(map_->num_nodes(), -1);
  occ_next_.assign(map_->num_nodes(), -1);
  blocked_.assign(map_->num_nodes(), 0);
  queue_.reserve(map_->num_nodes());
}

void PibtStepper::reset(const int32_t* goals, uint64_t seed) {
  rng_.reseed(seed);
  detours_ = 0;
  for (int i = 0; i < n_; ++i) {
    goal_[i] = goals[i];
    dist_[i] = cache_.to(goals[i]).data();
    stranded_[i] = 0;
    elapsed_[i] = 0;
    tie_[i] = rng_.uniform();
  }
}

void PibtStepper::recompute_detour(int i) {
  ++detours_;
  std::vector<int32_t>& d = detour_[i];
  d.assign(map_->num_nodes(), kUnreachable);  // allocates once per robot
  const int32_t* next = map_->next_table();
  queue_.clear();
  d[goal_[i]] = 0;
  queue_.push_back(goal_[i]);
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int v = queue_[head];
    for (int a = 1; a < kNumActions; ++a) {
      const int u = next[v * kNumActions + a];
      if (u >= 0 && !blocked_[u] && d[u] == kUnreachable) {
        d[u] = d[v] + 1;
        queue_.push_back(u);
      }
    }
  }
  if (d[pos_[i]] >= kUnreachable) {
    stranded_[i] = 1;  // done robots wall it off for good; keep the static table
    dist_[i] = cache_.to(goal_[i]).data();
  } else {
    dist_[i] = d.data();
  }
}

void PibtStepper::update_distances(int i) {
  const int p = pos_[i];
  const int32_t* d = dist_[i];
  if (stranded_[i] || p == goal_[i] || d[p] >= kUnreachable) return;
  const int32_t* next = map_->next_table() + p * kNumActions;
  for (int a = 1; a < kNumActions; ++a) {
    const int u = next[a];
    if (u >= 0 && d[u] < d[p] && !blocked_[u]) return;  // a way closer is open
  }
  recompute_detour(i);  // every closer neighbour is held by a done robot
}

bool PibtStepper::plan_robot(int i) {
  const int p = pos_[i];
  const int32_t* d = dist_[i];
  const int32_t* row = map_->next_table() + p * kNumActions;
  int cand[kNumActions];
  double key[kNumActions];
  int count = 0;
  for (int a = 0; a < kNumActions; ++a) {
    const int u = row[a];
    if (u < 0) continue;
    const double k = static_cast<double>(d[u]) + rng_.uniform();
    int j = count++;
    for (; j > 0 && key[j - 1] > k; --j) {  // insertion sort, nearest first
      key[j] = key[j - 1];
      cand[j] = cand[j - 1];
    }
    key[j] = k;
    cand[j] = u;
  }
  for (int c = 0; c < count; ++c) {
    const int u = cand[c];
    if (occ_next_[u] >= 0) continue;  // reserved (done robots reserve their own node)
    const int k = occ_now_[u];
    if (k >= 0 && k != i && next_[k] == p) continue;  // would swap with k
    occ_next_[u] = i;
    next_[i] = u;
    // Priority inheritance: k must leave u; if it cannot, it stays on u
    // (reserving it) and we backtrack to our next candidate.
    if (k >= 0 && k != i && next_[k] < 0 && !plan_robot(k)) continue;
    return true;
  }
  occ_next_[p] = i;
  next_[i] = p;
  return false;
}

void PibtStepper::step(const int32_t* positions, const int32_t* goals, const uint8_t* done,
                       int32_t* next) {
  pos_ = positions;
  next_ = next;
  order_.clear();
  for (int i = 0; i < n_; ++i) {
    const int p = positions[i];
    occ_now_[p] = i;
    next[i] = -1;
    if (done[i]) {
      next[i] = p;
      occ_next_[p] = i;
      blocked_[p] = 1;
      continue;
    }
    if (goals[i] != goal_[i]) {  // a new goal (lifelong): the old one was reached
      goal_[i] = goals[i];
      dist_[i] = cache_.to(goals[i]).data();  // allocates only for a goal never seen
      stranded_[i] = 0;
      elapsed_[i] = 0;
    } else if (p == goal_[i]) {
      elapsed_[i] = 0;
    } else {
      ++elapsed_[i];
    }
    priority_[i] = elapsed_[i] + tie_[i];
    order_.push_back(i);
  }
  for (const int i : order_) update_distances(i);
  std::sort(order_.begin(), order_.end(), [this](int a, int b) {
    return priority_[a] != priority_[b] ? priority_[a] > priority_[b] : a < b;
  });
  for (const int i : order_) {
    if (next[i] < 0) plan_robot(i);
  }
  for (int i = 0; i < n_; ++i) {
    occ_now_[positions[i]] = -1;
    occ_next_[next[i]] = -1;
    blocked_[positions[i]] = 0;
  }
  pos_ = nullptr;
  next_ = nullptr;
}

namespace {

using Clock = std::chrono::steady_clock;

std::string at(const GridMap& map, int node) {
  return "(" + std::to_string(map.x_of(node)) + "," + std::to_string(map.y_of(node)) + ")";
}

void check_task(const GridMap& map, const Task& task) {
  const int n = task.num_robots();
  if (static_cast<int>(task.goals.size()) != n)
    throw std::invalid_argument("PibtPlanner: task has different numbers of starts and goals");
  std::vector<uint8_t> start_used(map.num_nodes(), 0), goal_used(map.num_nodes(), 0);
  for (int i = 0; i < n; ++i) {
    const int s = task.starts[i], g = task.goals[i];
    if (s < 0 || s >= map.num_nodes() || g < 0 || g >= map.num_nodes())
      throw std::invalid_argument("PibtPlanner: robot " + std::to_string(i) +
                                  " has a node off the map");
    if (start_used[s] || goal_used[g])
      throw std::invalid_argument("PibtPlanner: robot " + std::to_string(i) +
                                  " shares its start or goal with another robot");
    start_used[s] = goal_used[g] = 1;
  }
}

}  // namespace

PlanResult PibtPlanner::solve(std::shared_ptr<const GridMap> map, const Task& task,
                              const PlannerLimits& limits) {
  const auto begin = Clock::now();
  const GridMap& m = *map;
  check_task(m, task);
  const int n = task.num_robots();
  PlanResult r;
  r.plan.paths.resize(n);
  std::vector<int32_t> pos = task.starts, next(n);
  std::vector<uint8_t> done(n, 0);
  int remaining = n;
  for (int i = 0; i < n; ++i) {
    r.plan.paths[i].push_back(pos[i]);
    if (pos[i] == task.goals[i]) {
      done[i] = 1;
      --remaining;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (m.component_of(task.starts[i]) != m.component_of(task.goals[i])) {
      r.message = "robot " + std::to_string(i) + " cannot reach its goal " +
                  at(m, task.goals[i]) + " from " + at(m, task.starts[i]);
      r.solve_s = std::chrono::duration<double>(Clock::now() - begin).count();
      return r;
    }
  }
  PibtStepper pibt(map, n);
  pibt.reset(task.goals.data(), seed_);
  int steps = 0;
  while (remaining > 0) {
    if (steps >= limits.max_steps) {
      r.message = "max_steps " + std::to_string(limits.max_steps) + " reached with " +
                  std::to_string(n - remaining) + " of " + std::to_string(n) +
                  " robots on their goals";
      break;
    }
    if (std::chrono::duration<double>(Clock::now() - begin).count() > limits.time_limit_s) {
      r.timed_out = true;
      r.message = "time limit " + std::to_string(limits.time_limit_s) + " s reached after " +
                  std::to_string(steps) + " steps with " + std::to_string(n - remaining) +
                  " of " + std::to_string(n) + " robots on their goals";
      break;
    }
    pibt.step(pos.data(), task.goals.data(), done.data(), next.data());
    ++steps;
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      pos[i] = next[i];
      r.plan.paths[i].push_back(pos[i]);
      if (pos[i] == task.goals[i]) {
        done[i] = 1;
        --remaining;
      }
    }
  }
  r.solved = remaining == 0;
  r.nodes_expanded = steps;
  r.nodes_generated = steps;
  if (r.solved) {
    r.message = std::to_string(steps) + " steps, " + std::to_string(pibt.detours()) +
                " distance tables recomputed around done robots";
  }
  r.solve_s = std::chrono::duration<double>(Clock::now() - begin).count();
  return r;
}

}  // namespace gp
