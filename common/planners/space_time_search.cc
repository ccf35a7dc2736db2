#include "planners/space_time_search.h"

#include <algorithm>
#include <queue>
#include <tuple>

namespace gp {

Reservations::Reservations(int nodes, int horizon)
    : nodes_(nodes),
      horizon_(horizon),
      at_(static_cast<size_t>(nodes) * static_cast<size_t>(horizon + 1), kFree),
      parked_from_(static_cast<size_t>(nodes), kNever),
      parked_by_(static_cast<size_t>(nodes), kFree) {}

int Reservations::last_visit(int v) const {
  for (int t = horizon_; t >= 0; --t)
    if (at_[index(v, t)] != kFree) return t;
  return -1;
}

void Reservations::add(int robot, const std::vector<int32_t>& path) {
  for (size_t t = 0; t < path.size(); ++t) at_[index(path[t], static_cast<int>(t))] = robot;
  parked_from_[path.back()] = static_cast<int32_t>(path.size());
  parked_by_[path.back()] = robot;
}

void Reservations::remove(const std::vector<int32_t>& path) {
  for (size_t t = 0; t < path.size(); ++t) at_[index(path[t], static_cast<int>(t))] = kFree;
  parked_from_[path.back()] = kNever;
  parked_by_[path.back()] = kFree;
}

void Reservations::clear() {
  std::fill(at_.begin(), at_.end(), kFree);
  std::fill(parked_from_.begin(), parked_from_.end(), kNever);
  std::fill(parked_by_.begin(), parked_by_.end(), kFree);
}

SpaceTimeSearch::SpaceTimeSearch(const GridMap& map, int horizon)
    : map_(map),
      horizon_(horizon),
      stamp_(static_cast<size_t>(map.num_nodes()) * static_cast<size_t>(horizon + 1), 0),
      parent_(stamp_.size(), -1) {}

std::vector<int32_t> SpaceTimeSearch::find(int robot, int start, int goal,
                                           const std::vector<int32_t>& dist,
                                           const Reservations& res, bool stay_rule, int64_t bound,
                                           cbs::Deadline* deadline) {
  std::vector<int32_t> path;
  const int earliest = res.last_visit(goal) + 1;  // no moving robot on goal after this
  if (++round_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    round_ = 1;
  }
  // (f, -t, node, t): lowest f, then the later step (deeper first).
  using Entry = std::tuple<int32_t, int32_t, int32_t, int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const auto push = [&](int v, int t, int from) {
    const size_t k = index(v, t);
    if (stamp_[k] == round_) return;
    stamp_[k] = round_;
    parent_[k] = from;
    open.emplace(t + dist[v], -t, v, t);
  };
  if (stay_rule && start == goal && earliest > 0) return path;
  push(start, 0, -1);
  while (!open.empty()) {
    if (deadline && deadline->expired()) return path;
    const auto [f, neg_t, v, t] = open.top();
    (void)f;
    (void)neg_t;
    open.pop();
    ++expanded_;
    if (v == goal && t >= earliest) {
      for (int k = static_cast<int>(index(v, t)); k >= 0; k = parent_[k])
        path.push_back(k % map_.num_nodes());
      std::reverse(path.begin(), path.end());
      return path;
    }
    if (t >= horizon_) continue;
    for (int a = 0; a < kNumActions; ++a) {
      const int u = map_.next(v, a);
      if (u < 0 || t + 1 + dist[u] > bound) continue;
      if (stay_rule && u == goal && t + 1 < earliest) continue;  // arriving is for good
      const int32_t there = res.occupant(u, t + 1);
      if (there != Reservations::kFree && there != robot) continue;
      if (u != v) {  // a swap with the robot on u now
        const int32_t now = res.occupant(u, t);
        if (now != Reservations::kFree && now != robot && res.occupant(v, t + 1) == now) continue;
      }
      push(u, t + 1, static_cast<int>(index(v, t)));
    }
  }
  return path;
}

}  // namespace gp
