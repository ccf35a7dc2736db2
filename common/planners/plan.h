#pragma once
// A joint plan: for each robot the node it occupies at t = 0, 1, ...; a robot
// stays on its last node after its path ends. A complete plan ends every
// path on the robot's goal.

#include <cstdint>
#include <string>
#include <vector>

#include "warehouse/grid_map.h"
#include "warehouse/tasks.h"

namespace gp {

struct Plan {
  std::vector<std::vector<int32_t>> paths;

  int num_robots() const { return static_cast<int>(paths.size()); }
  // Node of `robot` at time t (its last node once its path has ended).
  int32_t at(int robot, int t) const {
    const auto& p = paths[robot];
    return p[t < static_cast<int>(p.size()) ? t : static_cast<int>(p.size()) - 1];
  }
  // Length of the longest path minus one: the step the last robot arrives.
  int makespan() const;
  // Sum over robots of (path length - 1), the arrival steps.
  int64_t sum_of_costs() const;
};

// The action that takes a robot from node `from` to the adjacent node `to`
// (kWait when equal); -1 if they are not adjacent.
int action_between(const GridMap& map, int from, int to);

// The plan JSON (docs/design.md, "Plan JSON"): {"map": ..., "method": ...,
// "agents": [{"start": [x, y],
// "goal": [x, y], "path": [[x, y], ...]}]} in MovingAI coordinates.
std::string plan_json(const GridMap& map, const std::string& map_path, const std::string& method,
                      const Task& task, const Plan& plan);

}  // namespace gp
