// The planners section: the search limits of CBS and the planners, and the
// greedy method's epsilon.
#include "config/sections.h"

#include <string>

#include "config/field_checks.h"

namespace gp {

void load_planner_section(RunSetup& s, const FieldLocator& loc) {
  const proto::PlannerConfig& p = s.config.planners();
  if (p.has_time_limit_s()) {
    if (!(p.time_limit_s() > 0.0 && p.time_limit_s() <= 86400.0)) {
      loc.fail("planners.time_limit_s",
               "must be in (0, 86400], got " + std::to_string(p.time_limit_s()));
    }
    s.planner_limits.time_limit_s = p.time_limit_s();
  }
  if (p.has_max_nodes()) {
    s.planner_limits.max_nodes = checked_uint(loc, "planners.max_nodes", p.max_nodes());
  }
  if (p.has_greedy_epsilon()) {
    if (!(p.greedy_epsilon() >= 0.0 && p.greedy_epsilon() <= 1.0)) {
      loc.fail("planners.greedy_epsilon",
               "must be in [0, 1], got " + std::to_string(p.greedy_epsilon()));
    }
    s.greedy_epsilon = p.greedy_epsilon();
  }
  s.planner_limits.max_steps = s.sim.max_steps;
}

}  // namespace gp
