#include "planners/plan_validator.h"

#include <cstdlib>
#include <string>
#include <vector>

namespace gp {
namespace {

// Deliberately independent of WarehouseSim and of GridMap::next(): adjacency
// is decided from the cells' coordinates, occupancy from the paths alone.

std::string cell(const GridMap& map, int node) {
  return "(" + std::to_string(map.x_of(node)) + "," + std::to_string(map.y_of(node)) + ")";
}

std::string robot(int i) { return "robot " + std::to_string(i); }

PlanCheck fail(std::string error) { return PlanCheck{false, std::move(error)}; }

// Note for a robot that only stands on a cell because its path has ended.
std::string ended_note(const Plan& plan, int i, int t) {
  const int last = static_cast<int>(plan.paths[i].size()) - 1;
  if (t <= last) return "";
  return " (" + robot(i) + "'s path ended at t=" + std::to_string(last) + ")";
}

PlanCheck check_path(const GridMap& map, const Task& task, const Plan& plan, int i,
                     bool require_goals, GoalRule rule) {
  const auto& path = plan.paths[i];
  if (path.empty()) return fail(robot(i) + ": empty path");
  for (size_t t = 0; t < path.size(); ++t) {
    const int v = path[t];
    if (v < 0 || v >= map.num_nodes()) {
      return fail(robot(i) + " at t=" + std::to_string(t) + ": node " + std::to_string(v) +
                  " is off the map (" + std::to_string(map.num_nodes()) + " nodes)");
    }
    if (!map.is_free(map.x_of(v), map.y_of(v))) {
      return fail(robot(i) + " at t=" + std::to_string(t) + ": " + cell(map, v) +
                  " is an obstacle");
    }
  }
  if (path[0] != task.starts[i]) {
    return fail(robot(i) + " at t=0: path starts on " + cell(map, path[0]) + ", its start is " +
                cell(map, task.starts[i]));
  }
  for (size_t t = 1; t < path.size(); ++t) {
    const int u = path[t - 1], v = path[t];
    const int dist = std::abs(map.x_of(u) - map.x_of(v)) + std::abs(map.y_of(u) - map.y_of(v));
    if (dist > 1) {
      return fail(robot(i) + " at t=" + std::to_string(t - 1) + "->" + std::to_string(t) +
                  ": jumps from " + cell(map, u) + " to " + cell(map, v));
    }
  }
  if (require_goals) {
    const int goal = task.goals[i];
    if (path.back() != goal) {
      return fail(robot(i) + ": path ends on " + cell(map, path.back()) +
                  " at t=" + std::to_string(path.size() - 1) + ", its goal is " + cell(map, goal));
    }
    for (size_t t = 0; rule == GoalRule::kStay && t + 1 < path.size(); ++t) {
      if (path[t] == goal) {
        return fail(robot(i) + " at t=" + std::to_string(t) + ": reaches its goal " +
                    cell(map, goal) + " before its final step t=" +
                    std::to_string(path.size() - 1) + " (a robot on its goal is done)");
      }
    }
  }
  return {};
}

}  // namespace

PlanCheck validate_plan(const GridMap& map, const Task& task, const Plan& plan, bool require_goals,
                        GoalRule rule) {
  const int n = plan.num_robots();
  if (n != task.num_robots() || static_cast<int>(task.goals.size()) != task.num_robots()) {
    return fail("plan has " + std::to_string(n) + " paths, task " +
                std::to_string(task.num_robots()) + " starts and " +
                std::to_string(task.goals.size()) + " goals");
  }
  for (int i = 0; i < n; ++i) {
    const int s = task.starts[i], g = task.goals[i];
    if (s < 0 || s >= map.num_nodes() || g < 0 || g >= map.num_nodes()) {
      return fail(robot(i) + ": task start or goal is off the map");
    }
  }
  for (int i = 0; i < n; ++i) {
    PlanCheck c = check_path(map, task, plan, i, require_goals, rule);
    if (!c.ok) return c;
  }

  // Who stands on each node at time t (stamped, so nothing is cleared).
  std::vector<int> who_now(map.num_nodes(), -1), stamp_now(map.num_nodes(), -1);
  std::vector<int> who_next(map.num_nodes(), -1), stamp_next(map.num_nodes(), -1);
  const int horizon = plan.makespan();
  for (int i = 0; i < n; ++i) {  // t = 0
    const int v = plan.at(i, 0);
    if (stamp_now[v] == 0) {
      return fail("robots " + std::to_string(who_now[v]) + " and " + std::to_string(i) +
                  " are both on " + cell(map, v) + " at t=0");
    }
    stamp_now[v] = 0;
    who_now[v] = i;
  }
  for (int t = 0; t < horizon; ++t) {
    for (int i = 0; i < n; ++i) {  // vertex conflicts at t + 1
      const int v = plan.at(i, t + 1);
      if (stamp_next[v] == t + 1) {
        const int j = who_next[v];
        return fail("robots " + std::to_string(j) + " and " + std::to_string(i) + " are both on " +
                    cell(map, v) + " at t=" + std::to_string(t + 1) + ended_note(plan, j, t + 1) +
                    ended_note(plan, i, t + 1));
      }
      stamp_next[v] = t + 1;
      who_next[v] = i;
    }
    for (int i = 0; i < n; ++i) {  // swaps along an edge between t and t + 1
      const int u = plan.at(i, t), v = plan.at(i, t + 1);
      if (u == v || stamp_now[v] != t) continue;
      const int j = who_now[v];
      if (plan.at(j, t + 1) == u && i < j) {
        return fail("robots " + std::to_string(i) + " and " + std::to_string(j) + " swap " +
                    cell(map, u) + " <-> " + cell(map, v) + " at t=" + std::to_string(t) + "->" +
                    std::to_string(t + 1));
      }
    }
    who_now.swap(who_next);
    stamp_now.swap(stamp_next);
  }
  return {};
}

}  // namespace gp
