#pragma once
// The one interface every classical planner implements: an instance (map and
// task) in, a joint plan out. Plans obey the simulator's rules (no vertex or
// swap conflicts; under the stay rule a robot that reaches its goal stays
// there), so executing one in WarehouseSim gives zero collisions.

#include <cstdint>
#include <memory>
#include <string>

#include "planners/plan.h"
#include "warehouse/goal_rule.h"
#include "warehouse/grid_map.h"
#include "warehouse/tasks.h"

namespace gp {

// What a planner runs under: its limits and the simulator's goal rule.
struct PlannerLimits {
  double time_limit_s = 300.0;  // the paper's limit; ends the search cleanly
  int max_steps = 500;          // plans longer than this are a failure
  // Search memory bound (high-level nodes for CBS); exceeding it is a failure.
  int64_t max_nodes = 2'000'000;
  // CBS and PIBT plan under the stay rule whatever this says: such a plan is
  // valid under the standard rule too (each robot's last arrival is its
  // first), though not the standard rule's best. LaCAM searches under it.
  GoalRule goal_rule = GoalRule::kStay;
};

struct PlanResult {
  bool solved = false;
  bool timed_out = false;  // the time limit ended the search
  Plan plan;               // complete when solved; may be partial otherwise
  double solve_s = 0.0;
  int64_t nodes_expanded = 0;  // high-level nodes (CBS) or steps (PIBT)
  int64_t nodes_generated = 0;
  std::string message;  // why it failed, or statistics
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual PlanResult solve(std::shared_ptr<const GridMap> map, const Task& task,
                           const PlannerLimits& limits) = 0;
};

}  // namespace gp
