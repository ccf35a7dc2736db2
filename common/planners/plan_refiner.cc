#include "planners/plan_refiner.h"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "planners/space_time_search.h"
#include "util/rng.h"

namespace gp {
namespace {

constexpr int kMaxNeighbourhood = 30;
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
