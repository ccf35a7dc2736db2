#include "planners/prioritized.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <utility>
#include <vector>

#include "planners/distance_table.h"
#include "planners/space_time_search.h"
#include "util/rng.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;

// The space-time tables bound its memory: (max_steps + 1) * nodes entries
// each for the reservations (int32), A*'s visited marks and parents.
constexpr int64_t kMaxTableEntries = int64_t{1} << 26;

class Search {
 public:
  Search(std::shared_ptr<const GridMap> map, const Task& task, uint64_t seed, int max_attempts,
         const PlannerLimits& limits)
      : max_attempts_(max_attempts),
        map_(std::move(map)),
        task_(task),
        n_(task.num_robots()),
        nodes_(map_->num_nodes()),
        horizon_(limits.max_steps),
        limits_(limits),
        rng_(seed) {}

  PlanResult run() {
    const auto start = Clock::now();
    const auto seconds = [&] {
      return std::chrono::duration<double>(Clock::now() - start).count();
    };
    PlanResult r;
    const auto give_up = [&](std::string message) {
      r.message = std::move(message);
      r.solve_s = seconds();
      return r;
    };
    const int64_t entries = static_cast<int64_t>(horizon_ + 1) * nodes_;
    if (entries > kMaxTableEntries)
      return give_up("the reservation table for " + std::to_string(nodes_) + " nodes and " +
                     std::to_string(horizon_) + " steps exceeds " +
                     std::to_string(kMaxTableEntries) + " entries");
    DistanceCache cache(map_);
    dist_.resize(static_cast<size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      dist_[i] = &cache.to(task_.goals[i]);
      if ((*dist_[i])[task_.starts[i]] == kUnreachable)
        return give_up("no solution: robot " + std::to_string(i) + " cannot reach its goal");
    }
    if (const int k = walled_by_parked(); k >= 0)
      return give_up("no solution: robots that start on their goals wall robot " +
                     std::to_string(k) + " off");
    Reservations res(nodes_, horizon_);
    SpaceTimeSearch search(*map_, horizon_);

    // Robots on their goals are obstacles from t = 0 and come first; the
    // others by decreasing distance, ties at random.
    std::vector<int> order(static_cast<size_t>(n_));
    std::iota(order.begin(), order.end(), 0);
    std::vector<uint64_t> tie(static_cast<size_t>(n_));
    for (auto& t : tie) t = rng_.next();
    const auto parked = [&](int i) { return task_.starts[i] == task_.goals[i]; };
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      if (parked(a) != parked(b)) return parked(a);
      const int32_t da = (*dist_[a])[task_.starts[a]], db = (*dist_[b])[task_.starts[b]];
      if (da != db) return da > db;
      return tie[a] < tie[b];
    });
    const int fixed = static_cast<int>(std::count_if(order.begin(), order.end(), parked));

    cbs::Deadline deadline(limits_.time_limit_s);
    std::vector<std::vector<int32_t>> paths(static_cast<size_t>(n_));
    for (;;) {
      ++r.nodes_generated;
      res.clear();
      int failed = -1;
      for (const int i : order) {
        paths[i] = search.find(i, task_.starts[i], task_.goals[i], *dist_[i], res,
                               /*stay_rule=*/true, horizon_, &deadline);
        if (paths[i].empty()) {
          failed = i;
          break;
        }
        res.add(i, paths[i]);
      }
      r.nodes_expanded = search.expanded();
      if (failed < 0) {
        r.solved = true;
        r.plan.paths = std::move(paths);
        r.message = std::to_string(r.nodes_generated) + " attempts";
        r.solve_s = seconds();
        return r;
      }
      if (deadline.expired_now()) {
        r.timed_out = true;
        return give_up("time limit after " + std::to_string(r.nodes_generated) + " attempts");
      }
      if (max_attempts_ > 0 && r.nodes_generated >= max_attempts_)
        return give_up("no plan in " + std::to_string(max_attempts_) + " attempts");
      // The robot that found no path goes first among the moving robots
      // (robots on their goals never fail: they come first, and
      // walled_by_parked() checked that they wall nobody off).
      const auto at = std::find(order.begin(), order.end(), failed);
      std::rotate(order.begin() + fixed, at, at + 1);
    }
  }

 private:
  // A robot whose goal no path reaches around the robots that start on
  // theirs (they never move), or -1.
  int walled_by_parked() {
    std::vector<uint8_t> blocked(static_cast<size_t>(nodes_), 0);
    for (int i = 0; i < n_; ++i)
      if (task_.starts[i] == task_.goals[i]) blocked[task_.starts[i]] = 1;
    std::vector<uint32_t> mark(static_cast<size_t>(nodes_), 0);
    std::vector<int32_t> queue;
    const int32_t* next = map_->next_table();
    for (int i = 0; i < n_; ++i) {
      const int s = task_.starts[i], g = task_.goals[i];
      if (s == g) continue;
      const uint32_t stamp = static_cast<uint32_t>(i) + 1;
      queue.assign(1, s);
      mark[s] = stamp;
      bool reached = false;
      for (size_t head = 0; head < queue.size() && !reached; ++head) {
        for (int a = 1; a < kNumActions; ++a) {
          const int u = next[queue[head] * kNumActions + a];
          if (u < 0 || blocked[u] || mark[u] == stamp) continue;
          reached = reached || u == g;
          mark[u] = stamp;
          queue.push_back(u);
        }
      }
      if (!reached) return i;
    }
    return -1;
  }

  const int max_attempts_;
  std::shared_ptr<const GridMap> map_;
  const Task& task_;
  const int n_, nodes_, horizon_;
  const PlannerLimits limits_;
  Rng rng_;
  std::vector<const std::vector<int32_t>*> dist_;
};

}  // namespace

PlanResult PrioritizedPlanner::solve(std::shared_ptr<const GridMap> map, const Task& task,
                                     const PlannerLimits& limits) {
  check_planner_task(*map, task, "PrioritizedPlanner");
  Search search(std::move(map), task, seed_, max_attempts_, limits);
  return search.run();
}

}  // namespace gp
