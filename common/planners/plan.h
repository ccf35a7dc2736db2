#pragma once
// A joint plan: for each robot the node it occupies at t = 0, 1, ...; a robot
// stays on its last node after its path ends. A complete plan ends every
// path on the robot's goal.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "warehouse/goal_rule.h"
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

// Throws std::invalid_argument("<planner>: ...") for a task a planner cannot
// take: different numbers of starts and goals, a node off the map, two
// robots sharing a start or a goal.
void check_planner_task(const GridMap& map, const Task& task, const std::string& planner);

// The action that takes a robot from node `from` to the adjacent node `to`
// (kWait when equal); -1 if they are not adjacent.
int action_between(const GridMap& map, int from, int to);

// How a plan fared when the simulator executed it (one episode of `graphprox
// plan`): what the plan JSON records beside the paths.
struct PlanOutcome {
  uint64_t seed = 0;
  int episode = 1;    // which episode of `graphprox eval --seed S`, from 1
  int max_steps = 0;  // the episode's step limit
  int steps = 0;      // steps simulated (the episode ends when all arrived or at max_steps)
  GoalRule goal_rule = GoalRule::kStay;
  // Per robot: the step it first stood on its goal (standard rule: began its
  // final stay there), nullopt if it never did.
  std::vector<std::optional<int>> arrival;
  // Whole-instance planners (cbs): whether the search returned a solution.
  // nullopt for methods that decide step by step (pibt, greedy, random, learned).
  std::optional<bool> planner_solved;
  bool timed_out = false;  // the method hit its own compute time limit
  // As the tool measured them (sim/episode_metrics.h).
  int arrived = 0, makespan = 0;
  int64_t sum_of_costs = 0, moves_of_arrived = 0;
  int64_t vertex_collisions = 0, edge_collisions = 0, illegal_actions = 0;
  int walled_off = 0;
  // Generated floors have no .map file: their rows are written into the JSON.
  bool embed_grid = false;
};

// The plan JSON (version 2; docs/design.md, "Plan JSON"), written by
// `graphprox plan`. One object; the "agents" array has one line per robot. Coordinates are
// MovingAI's: [x, y], x the column, y the row, origin top-left.
//
//   "format": "graphprox-plan", "version": 2
//   "map"           the map's path (or the generator's description)
//   "map_size"      [width, height]
//   "grid"          only for generated floors: the rows, '.' free, '@' obstacle
//   "method", "seed"  what ran, with "episode": this plan is episode K (from 1)
//   "episode"       of `graphprox eval --seed S` with the same flags
//   "max_steps"     the step limit of the episode
//   "goal_rule"     "stay": a robot that stands on its goal is done there and
//                   never moves again (reaching it at t = 0 counts);
//                   "standard": it may leave again, and its arrival is the
//                   first step of its final stay on the goal
//   "steps"         steps simulated: max(arrival) when every robot arrived,
//                   else max_steps (the episode only ends early when all arrived)
//   "finished"      every robot arrived within max_steps
//   "planner_solved"  true/false for a whole-instance planner (cbs: did its
//                   search return a solution; when not, the robots waited in
//                   place for max_steps); null for step-by-step methods
//   "timed_out"     the method hit its compute time limit (--time-limit)
//   "metrics"       what the tool measured: robots, arrived, makespan,
//                   sum_of_costs, moves_of_arrived, vertex_collisions,
//                   edge_collisions, illegal_actions, walled_off (stay rule:
//                   robots not home that robots parked on their goals wall
//                   off from theirs)
//   "agents"        per robot {"start": [x, y], "goal": [x, y],
//                   "arrival": t or null, "path": [[x, y], ...]}
//
// path[t] is the robot's cell after step t (path[0] = start). An arrived
// robot's path ends on its arrival step (it stays on its goal after that);
// a robot that never arrived has steps + 1 cells, every simulated step. So
// for every robot len(path) - 1 is its cost, and:
//   arrival     first t with path[t] == goal, null if none (standard rule:
//               the last t, where the path ends on the goal)
//   makespan    max_steps if some arrival is null, else the largest arrival
//               (0 when every robot starts on its goal)
//   sum_of_costs  sum over robots of arrival, max_steps where it is null
//   moves_of_arrived  moves (path[t] != path[t-1]) of the arrived robots;
//               eval's avg path = moves_of_arrived / arrived
//   success %   100 * arrived / robots
// exactly as `graphprox eval` computes them (sim/episode_metrics.h). The
// collision counts are conflicts the simulator prevented among intended
// moves; the executed paths never conflict, so they cannot be recomputed.
// deploy/check_plan.py is an independent checker of these files.
//
// Readers of version 1 (map, method, agents with start, goal and path) read
// version 2 unchanged.
std::string plan_json(const GridMap& map, const std::string& map_path, const std::string& method,
                      const Task& task, const Plan& plan, const PlanOutcome& outcome);

}  // namespace gp
