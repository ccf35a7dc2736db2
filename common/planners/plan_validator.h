#pragma once
// An independent check of a joint plan against the simulator's rules; every
// planner test uses it as its pass/fail check, not the planner's own word.
// It shares no code with the planners or the simulator beyond the map.

#include <string>

#include "planners/plan.h"
#include "warehouse/goal_rule.h"

namespace gp {

struct PlanCheck {
  bool ok = true;
  std::string error;  // the first problem found, with robot, time and cell
};

// Checks: one path per robot, each starts on the robot's start; every step
// stays or moves to a free 4-neighbour (no jumps, no obstacles, nothing off
// the map); no two robots on one node at any time (a robot stays on its last
// node forever); no two robots swap along an edge. If `require_goals`, every
// path ends on its goal and, under the stay rule, does not visit the goal
// earlier (a robot on its goal is done and stays).
PlanCheck validate_plan(const GridMap& map, const Task& task, const Plan& plan,
                        bool require_goals = true, GoalRule rule = GoalRule::kStay);

}  // namespace gp
