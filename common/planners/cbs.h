#pragma once
// Conflict-Based Search, optimal for sum of costs under the simulator's rules.
//
//   G. Sharon, R. Stern, A. Felner, N. Sturtevant. Conflict-based search for
//   optimal multi-agent pathfinding. Artificial Intelligence 219, 2015.
//
// Improvements implemented (each keeps optimality):
//  * Prioritising conflicts, cardinal > semi-cardinal > non-cardinal, decided
//    with multi-valued decision diagrams (MDDs) of each robot's optimal paths
//    (ICBS: Boyarski et al., IJCAI 2015).
//  * Bypassing conflicts: a child path of equal cost with fewer conflicts
//    replaces the parent's instead of splitting (Boyarski et al., 2015).
//  * The CG heuristic: the minimum vertex cover of the cardinal-conflict graph
//    is an admissible high-level heuristic, evaluated lazily when a node is
//    first popped (Felner et al., ICAPS 2018).
//  * Target reasoning: when a robot passes the goal of a robot that already
//    sits there, the split is "the finished robot arrives later" versus "the
//    other robot avoids that goal from then on" (Li et al., AIJ 2021).
//  * A conflict-avoidance table (CAT) breaks ties in the low-level search
//    towards paths with fewer conflicts with the other robots.
//
// Low level: space-time A* with the true-distance (BFS) heuristic, vertex and
// edge constraints, and the goal rule: a robot on its goal is done and stays
// there, so a path may end on the goal only after the last constraint that
// forbids that cell to the robot, and never passes through its goal earlier.
// Conflicts are vertex conflicts (including with a robot resting on its goal)
// and swaps; following into a vacated cell and rotations are allowed, as in
// the simulator.
//
// Limits: the time limit ends the search cleanly (timed_out), and at most
// limits.max_nodes high-level nodes are generated, which bounds memory.

#include "planners/planner.h"

namespace gp {

class CbsPlanner final : public Planner {
 public:
  std::string name() const override { return "cbs"; }
  PlanResult solve(std::shared_ptr<const GridMap> map, const Task& task,
                   const PlannerLimits& limits) override;
};

}  // namespace gp
