#pragma once
// Prioritised planning under the stay rule (M. Erdmann, T. Lozano-Pérez, "On
// multiple moving objects", Algorithmica 2, 1987; as a MAPF baseline e.g. in
// R. Stern et al., "Multi-Agent Pathfinding: Definitions, Variants, and
// Benchmarks", SoCS 2019). Robots are planned one after another, each by
// space-time A* around the paths of those planned before it, which it treats
// as moving obstacles; a robot's goal becomes an obstacle for good from its
// arrival on.
//
// Why it is here: under the stay rule a robot parked on its goal walls off
// whatever lies behind it, so the order of arrivals decides an episode (in a
// 1-wide aisle, a robot whose goal lies deeper must get there first). PIBT
// decides one step at a time and can only hold a robot back once it stands
// at its goal; here the order falls out of the plan: a robot that finds its
// way walled off by an earlier robot's arrival goes first in the next
// attempt, and the earlier robot then arrives only after it has passed.
//
// The rules a path keeps: no node shared with an earlier path at the same
// time, no swap along an edge, the robot never steps onto its own goal
// before its final arrival (it would be done there), and it arrives only
// once no earlier path uses the goal again. A robot that starts on its goal
// is done from t = 0 and planned first.
//
// Restarts: when a robot finds no path (walled off, or its start run over
// before it could leave), the attempt ends and that robot moves to the front
// of the order; attempts go on until a plan is found or the time limit.
// Incomplete, like every prioritised planner.

#include <cstdint>
#include <memory>
#include <string>

#include "planners/planner.h"

namespace gp {

class PrioritizedPlanner final : public Planner {
 public:
  // `seed` breaks ties in the first order (robots with longer trips first).
  // `max_attempts` (0: no bound) ends the search as a failure after that many
  // attempts, for callers that would rather give up early than wait out the
  // time limit on an instance the order cannot fix.
  explicit PrioritizedPlanner(uint64_t seed = 0, int max_attempts = 0)
      : seed_(seed), max_attempts_(max_attempts) {}
  std::string name() const override { return "pp"; }
  // solved = false with timed_out at the time limit; with a message saying
  // so after max_attempts attempts; with a message starting
  // "no solution" when a robot cannot reach its goal at all, or robots that
  // start on their goals wall one off; a message saying the reservation table
  // would exceed its memory bound on floors too large for max_steps.
  // nodes_expanded counts A* expansions, nodes_generated the attempts.
  // Throws std::invalid_argument for a malformed task.
  PlanResult solve(std::shared_ptr<const GridMap> map, const Task& task,
                   const PlannerLimits& limits) override;

 private:
  uint64_t seed_;
  int max_attempts_;
};

}  // namespace gp
