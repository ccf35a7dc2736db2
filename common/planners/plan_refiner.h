#pragma once
// Large-neighbourhood refinement of a complete plan (after MAPF-LNS, J. Li et
// al., IJCAI 2021, and the refiners of K. Okumura's lacam3): a few robots'
// paths are removed and re-planned one at a time, each by space-time A*
// against every other path, and the change is kept when their sum of costs
// did not grow. The plan stays valid after every step: re-planned paths
// avoid vertex and swap conflicts with all the others, robots that have
// finished (on their goal for good) are obstacles from then on, and a path
// ends on its goal only once no other robot passes there later. Under the
// stay rule a path never touches its goal before its end.

#include <cstdint>

#include "planners/plan.h"

namespace gp {

struct RefineStats {
  int64_t cost_before = 0, cost_after = 0;  // sums of costs (Plan::sum_of_costs)
  int64_t neighbourhoods = 0, accepted = 0, improved = 0;
};

// Refines `plan` (complete and valid for `task` on `map` under `rule`, every
// path within `max_steps`) in place until `time_limit_s` has passed (at
// least one neighbourhood is tried, whatever the limit).
// `dist[i]`: robot i's distances to its goal. Neighbourhoods of 1 to 30
// robots (at most a quarter of them) are drawn from `seed`.
RefineStats refine_plan(const GridMap& map, const Task& task,
                        const std::vector<const std::vector<int32_t>*>& dist, GoalRule rule,
                        int max_steps, uint64_t seed, double time_limit_s, Plan& plan);

}  // namespace gp
