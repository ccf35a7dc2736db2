#include "planners/scatter_paths.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <queue>
#include <tuple>

#include "util/rng.h"

namespace gp {
namespace {

constexpr int32_t kUnvisited = -2;

// A* entry: meetings so far, f = g + h, node, g, parent. Fewest meetings
// first, then the shortest, then the lower node id (deterministic).
using Entry = std::tuple<int64_t, int32_t, int32_t, int32_t, int32_t>;

}  // namespace

ScatterPaths::ScatterPaths(const GridMap& map, const Task& task,
                           const std::vector<const std::vector<int32_t>*>& dist, uint64_t seed,
                           int margin, double time_limit_s)
    : map_(map), task_(task), dist_(dist) {
  const auto start = std::chrono::steady_clock::now();
  const auto expired = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
           time_limit_s;
  };
  const int n = task.num_robots();
  const size_t nodes = static_cast<size_t>(map.num_nodes());
  at_.resize(nodes);
  ends_.resize(nodes);
  paths_.resize(static_cast<size_t>(n));
  parent_.assign(nodes, kUnvisited);
  Rng rng(seed);
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::vector<int32_t>> kept;
  int64_t last = 0;
  for (int round = 0; round < 2 || collisions_ < last; ++round) {
    last = collisions_;
    for (int k = n - 1; k > 0; --k) std::swap(order[k], order[rng.below(k + 1)]);
    bool complete = true;
    for (const int i : order) {
      if (expired()) {
        complete = false;
        break;
      }
      clear(i);
      plan_one(i, margin);
      enroll(i);
    }
    if (!complete) break;
    ++rounds_;
    kept = paths_;
    kept_collisions_ = collisions_;
    if (collisions_ == 0) break;
  }
  if (rounds_ > 0) paths_ = std::move(kept);  // else the robots planned so far
  next_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const auto& p = paths_[i];
    for (size_t t = 0; t + 1 < p.size(); ++t) next_[i][p[t]] = p[t + 1];
  }
}

// Meetings of a step from `from` at t_from to `to` with the enrolled paths.
int64_t ScatterPaths::meetings(int from, int to, int t_from) const {
  const size_t t_to = static_cast<size_t>(t_from) + 1;
  int64_t count = 0;
  const auto& at_to = at_[to];
  const auto& at_from = at_[from];
  if (t_to < at_to.size()) count += static_cast<int64_t>(at_to[t_to].size());
  if (t_to < at_from.size() && static_cast<size_t>(t_from) < at_to.size()) {
    for (const int j : at_from[t_to])
      for (const int k : at_to[t_from]) count += j == k;
  }
  for (const int end : ends_[to]) count += static_cast<int>(t_to) > end;
  return count;
}

void ScatterPaths::enroll(int robot) {
  const auto& p = paths_[robot];
  if (p.empty()) return;
  for (size_t t = 0; t < p.size(); ++t) {
    if (t > 0) collisions_ += meetings(p[t - 1], p[t], static_cast<int>(t) - 1);
    auto& slots = at_[p[t]];
    if (slots.size() <= t) slots.resize(t + 1);
    slots[t].push_back(robot);
  }
  const int end = static_cast<int>(p.size()) - 1;
  ends_[p.back()].push_back(end);
  const auto& slots = at_[p.back()];
  for (size_t t = static_cast<size_t>(end) + 1; t < slots.size(); ++t)
    collisions_ += static_cast<int64_t>(slots[t].size());
}

void ScatterPaths::clear(int robot) {
  const auto& p = paths_[robot];
  if (p.empty()) return;
  for (size_t t = 0; t < p.size(); ++t) {
    auto& slot = at_[p[t]][t];
    slot.erase(std::find(slot.begin(), slot.end(), robot));
    if (t > 0) collisions_ -= meetings(p[t - 1], p[t], static_cast<int>(t) - 1);
  }
  const int end = static_cast<int>(p.size()) - 1;
  auto& ends = ends_[p.back()];
  ends.erase(std::find(ends.begin(), ends.end(), end));
  const auto& slots = at_[p.back()];
  for (size_t t = static_cast<size_t>(end) + 1; t < slots.size(); ++t)
    collisions_ -= static_cast<int64_t>(slots[t].size());
}

// A* over nodes (time = steps so far; no waiting) for the path with the
// fewest meetings within the length bound. Keeps the old path when none is
// found (the bound always admits a shortest path, so only for a robot that
// cannot reach its goal).
bool ScatterPaths::plan_one(int robot, int margin) {
  const std::vector<int32_t>& d = *dist_[robot];
  const int s = task_.starts[robot], g = task_.goals[robot];
  const int32_t bound = d[s] + margin;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  open.emplace(0, d[s], s, 0, -1);
  used_.clear();
  bool found = false;
  while (!open.empty()) {
    const auto [c, f, v, gv, parent] = open.top();
    (void)f;
    open.pop();
    if (parent_[v] != kUnvisited) continue;
    parent_[v] = parent;
    used_.push_back(v);
    if (v == g) {
      found = true;
      break;
    }
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map_.next(v, a);
      if (u < 0 || u == s || parent_[u] != kUnvisited || d[u] + gv + 1 > bound) continue;
      open.emplace(c + meetings(v, u, gv), gv + 1 + d[u], u, gv + 1, v);
    }
  }
  if (found) {
    auto& p = paths_[robot];
    p.clear();
    for (int v = g; v >= 0; v = parent_[v]) p.push_back(v);
    std::reverse(p.begin(), p.end());
  }
  for (const int v : used_) parent_[v] = kUnvisited;
  return found;
}

}  // namespace gp
