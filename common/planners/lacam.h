#pragma once
// LaCAM, Lazy Constraints Addition search for MAPF: K. Okumura, "LaCAM:
// Search-Based Algorithm for Quick Multi-Agent Pathfinding", AAAI 2023.
//
// A depth-first search over joint configurations. Each configuration's
// successor comes from a configuration generator (PIBT, one step), run
// under a chain of constraints ("robot i goes to node v"); each time a
// configuration is visited, one more constraint chain of a breadth-first
// tree is tried, so that, given time, every successor of every reachable
// configuration is generated. LaCAM is therefore complete: it finds a
// solution when one exists, and when it has generated every reachable
// configuration without reaching the goals it reports that there is none.
//
// Under either goal rule (PlannerLimits::goal_rule). Under the standard MAPF
// rule, LaCAM's own, a robot may leave its goal again and a plan ends where
// all are on their goals at once. Under the stay rule a robot on its goal is
// done and stays (a configuration-level fact, so the search needs no more
// state): every successor keeps those robots where they are, arrivals that
// would wall another robot off from its goal are not generated, and "no
// solution" means none under that rule. The stay rule makes the successor
// generator's job much harder (arrivals are for good), and its plans are
// far longer than PIBT's on dense floors.
//
// As in Okumura's lacam3 ("Engineering LaCAM*", AAMAS 2024): the generator
// is PIBT with the swap operation, run ten times per visit keeping the
// lowest edge cost plus sum of distances, and each robot first tries the
// next node of its space-utilisation path (planners/scatter_paths.h, up to
// half the time limit to compute). LaCAM* gives its own search half the
// time left after the first plan and then refines the plan
// (planners/plan_refiner.h) until the limit.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planners/planner.h"

namespace gp {

// A configuration's move preferences for the successor generator, e.g. a
// policy's probabilities: given the robots' nodes, goals, done flags (the
// stay rule's; all 0 under the standard rule) and LaCAM's priorities, writes
// num_robots * kNumActions values in [0, 1] to `out`; higher goes first
// among moves of equal distance to the goal.
using LacamPreferences =
    std::function<void(const std::shared_ptr<const GridMap>& map, const std::vector<int32_t>& nodes,
                       const std::vector<int32_t>& goals, const std::vector<uint8_t>& done,
                       const std::vector<float>& priority, float* out)>;

class LacamPlanner final : public Planner {
 public:
  // `seed` drives the tie-breaking of the configuration generator and the
  // order in which constraints are tried. `anytime`: LaCAM* (Okumura, IJCAI
  // 2023): after the first solution the search goes on, keeping each
  // configuration's cheapest known route (sum of costs) up to date as new
  // edges between known configurations appear and pruning what cannot beat
  // the best plan (sum of distances as the bound), until the time limit or
  // until nothing is left to search, which proves the plan optimal.
  // `preferences` (optional): the generator's robots break ties among
  // equally short moves by them, computed once per new configuration,
  // instead of at random; `name` then names the method.
  explicit LacamPlanner(uint64_t seed = 0, bool anytime = false,
                        LacamPreferences preferences = nullptr, std::string name = "")
      : seed_(seed),
        anytime_(anytime),
        preferences_(std::move(preferences)),
        name_(name.empty() ? (anytime ? "lacam-star" : "lacam") : std::move(name)) {}
  std::string name() const override { return name_; }
  // LaCAM* returns its best plan at the time limit (solved, not timed
  // out; the message gives the first and final sum of costs).
  // solved = false with timed_out at the time limit, at limits.max_nodes
  // configurations, or with a solution longer than limits.max_steps (the
  // message says which); solved = false, timed_out = false and a message
  // starting "no solution" when the search space is exhausted.
  // nodes_expanded counts configuration visits, nodes_generated new
  // configurations. Throws std::invalid_argument for a malformed task.
  PlanResult solve(std::shared_ptr<const GridMap> map, const Task& task,
                   const PlannerLimits& limits) override;

 private:
  uint64_t seed_;
  bool anytime_;
  LacamPreferences preferences_;
  std::string name_;
};

}  // namespace gp
