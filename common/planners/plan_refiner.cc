#include "planners/plan_refiner.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>
#include <queue>
#include <tuple>

#include "util/rng.h"

namespace gp {
namespace {

constexpr int kMaxNeighbourhood = 30;
constexpr int32_t kFree = -1;
constexpr int32_t kNever = std::numeric_limits<int32_t>::max();

// Every path's nodes over time, and where finished robots stay for good.
class Reservations {
 public:
  Reservations(int nodes, int horizon)
      : nodes_(nodes),
        horizon_(horizon),
        at_(static_cast<size_t>(nodes) * static_cast<size_t>(horizon + 1), kFree),
        parked_from_(static_cast<size_t>(nodes), kNever) {}

  int horizon() const { return horizon_; }
  // The robot on v at step t (kFree for none), including finished ones.
  int32_t occupant(int v, int t) const {
    const int32_t r = at_[index(v, t)];
    return r != kFree || t < parked_from_[v] ? r : parked_by_[v];
  }
  // The last step at which a moving path is on v, -1 when none is.
  int last_visit(int v) const {
    for (int t = horizon_; t >= 0; --t)
      if (at_[index(v, t)] != kFree) return t;
    return -1;
  }

  void add(int robot, const std::vector<int32_t>& path) {
    if (parked_by_.empty()) parked_by_.assign(static_cast<size_t>(nodes_), kFree);
    for (size_t t = 0; t < path.size(); ++t) at_[index(path[t], static_cast<int>(t))] = robot;
    parked_from_[path.back()] = static_cast<int32_t>(path.size());
    parked_by_[path.back()] = robot;
  }
  void remove(const std::vector<int32_t>& path) {
    for (size_t t = 0; t < path.size(); ++t) at_[index(path[t], static_cast<int>(t))] = kFree;
    parked_from_[path.back()] = kNever;
    parked_by_[path.back()] = kFree;
  }

 private:
  size_t index(int v, int t) const {
    return static_cast<size_t>(t) * static_cast<size_t>(nodes_) + static_cast<size_t>(v);
  }
  int nodes_, horizon_;
  std::vector<int32_t> at_, parked_from_, parked_by_;
};

// Space-time A* for one robot against the reservations.
class SpaceTimeSearch {
 public:
  SpaceTimeSearch(const GridMap& map, int horizon)
      : map_(map),
        horizon_(horizon),
        stamp_(static_cast<size_t>(map.num_nodes()) * static_cast<size_t>(horizon + 1), 0),
        parent_(stamp_.size(), -1) {}

  // The cheapest path from `start` ending on `goal` for good, costing at
  // most `bound` (steps to its end); empty when there is none.
  std::vector<int32_t> find(int robot, int start, int goal, const std::vector<int32_t>& dist,
                            const Reservations& res, bool stay_rule, int64_t bound) {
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
      const auto [f, neg_t, v, t] = open.top();
      (void)f;
      (void)neg_t;
      open.pop();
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
        if (there != kFree && there != robot) continue;
        if (u != v) {  // a swap with the robot on u now
          const int32_t now = res.occupant(u, t);
          if (now != kFree && now != robot && res.occupant(v, t + 1) == now) continue;
        }
        push(u, t + 1, static_cast<int>(index(v, t)));
      }
    }
    return path;
  }

 private:
  size_t index(int v, int t) const {
    return static_cast<size_t>(t) * static_cast<size_t>(map_.num_nodes()) + static_cast<size_t>(v);
  }
  const GridMap& map_;
  int horizon_;
  std::vector<uint32_t> stamp_;
  std::vector<int32_t> parent_;
  uint32_t round_ = 0;
};

int64_t cost_of(const std::vector<int32_t>& path) { return static_cast<int64_t>(path.size()) - 1; }

}  // namespace

RefineStats refine_plan(const GridMap& map, const Task& task,
                        const std::vector<const std::vector<int32_t>*>& dist, GoalRule rule,
                        int max_steps, uint64_t seed, double time_limit_s, Plan& plan) {
  const auto start = std::chrono::steady_clock::now();
  const auto expired = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
           time_limit_s;
  };
  RefineStats stats;
  stats.cost_before = stats.cost_after = plan.sum_of_costs();
  const int n = plan.num_robots();
  if (n < 2) return stats;
  const bool stay_rule = rule == GoalRule::kStay;
  // Paths that grow past twice the makespan will not lower the sum of costs;
  // the bound keeps the space-time tables small on large floors.
  const int horizon = std::min(max_steps, 2 * plan.makespan() + 32);
  if (plan.makespan() > horizon) return stats;
  Reservations res(map.num_nodes(), horizon);
  for (int i = 0; i < n; ++i) res.add(i, plan.paths[i]);
  SpaceTimeSearch search(map, horizon);
  Rng rng(seed);
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::vector<int32_t>> fresh;
  do {
    for (int k = n - 1; k > 0; --k) std::swap(order[k], order[rng.below(k + 1)]);
    const int size =
        std::max(1, std::min<int>(1 + static_cast<int>(rng.below(kMaxNeighbourhood)), n / 4));
    for (int first = 0; first + size <= n; first += size) {
      if (stats.neighbourhoods > 0 && expired()) break;  // always one, for any limit
      ++stats.neighbourhoods;
      int64_t old_cost = 0, floor_left = 0;
      for (int k = first; k < first + size; ++k) {
        const int i = order[k];
        old_cost += cost_of(plan.paths[i]);
        floor_left += (*dist[i])[task.starts[i]];
        res.remove(plan.paths[i]);
      }
      fresh.assign(static_cast<size_t>(size), {});
      int64_t new_cost = 0;
      bool ok = true;
      for (int k = 0; k < size && ok; ++k) {
        const int i = order[first + k];
        floor_left -= (*dist[i])[task.starts[i]];
        fresh[k] = search.find(i, task.starts[i], task.goals[i], *dist[i], res, stay_rule,
                               old_cost - new_cost - floor_left);
        ok = !fresh[k].empty();
        if (!ok) break;
        new_cost += cost_of(fresh[k]);
        res.add(i, fresh[k]);
      }
      const bool keep = ok && new_cost <= old_cost;
      for (int k = 0; k < size; ++k) {
        const int i = order[first + k];
        if (!keep && !fresh[k].empty()) res.remove(fresh[k]);
        if (keep) plan.paths[i] = std::move(fresh[k]);
      }
      if (!keep) {
        for (int k = first; k < first + size; ++k) res.add(order[k], plan.paths[order[k]]);
        continue;
      }
      ++stats.accepted;
      stats.improved += new_cost < old_cost;
      stats.cost_after += new_cost - old_cost;
    }
  } while (!expired());
  return stats;
}

}  // namespace gp
