#pragma once
// PIBT, Priority Inheritance with Backtracking: K. Okumura, M. Machida,
// X. Défago, Y. Tamura, "Priority Inheritance with Backtracking for Iterative
// Multi-agent Path Finding", IJCAI 2019, and Artificial Intelligence 310
// (2022) 103752.
//
// One step at a time: robots decide in order of priority (elapsed steps since
// the robot last reached a goal, plus a seeded tie-breaker in [0, 1)); each
// tries its neighbours and its own node in order of BFS distance to its goal
// (random tie-breaking), reserving the first free one. A robot that wants the
// node of a robot that has not decided yet passes its priority on to it
// (inheritance); if that robot finds no node, the asker tries its next
// candidate (backtracking). The result never has two robots on one node nor
// two robots swapping along an edge.
//
// Difference from the textbook algorithm, forced by our simulator: a robot
// that reaches its goal is done and never moves again, so done robots are
// static obstacles (never pushed). Because they can cut shortest paths, a
// robot whose every closer neighbour is held by a done robot switches to a
// distance table recomputed around the done robots (at most one BFS per such
// event; robots cut off from their goal keep the static table). Lifelong
// goals (no done robots, goals that change) work too: a changed goal resets
// the robot's elapsed time.

#include <cstdint>
#include <memory>
#include <vector>

#include "planners/distance_table.h"
#include "planners/planner.h"
#include "util/rng.h"
#include "warehouse/grid_map.h"

namespace gp {

// Computes the next node of every robot for one step. Allocates in the
// constructor, in reset(), and once per goal the first time it is seen (the
// distance table); step() itself allocates nothing. Not thread-safe.
class PibtStepper {
 public:
  PibtStepper(std::shared_ptr<const GridMap> map, int num_robots);

  // Starts an episode: elapsed times to zero, tie-breakers drawn from `seed`,
  // distance tables for `goals` (num_robots entries) computed or reused.
  void reset(const int32_t* goals, uint64_t seed);

  // Writes next[i] for every robot: a node equal or adjacent to
  // positions[i]; robots with done[i] != 0 stay. Positions must be distinct
  // nodes. Goals may differ from the last call (lifelong goals).
  void step(const int32_t* positions, const int32_t* goals, const uint8_t* done, int32_t* next);

  int num_robots() const { return n_; }
  const GridMap& map() const { return *map_; }
  // Distance tables recomputed around done robots so far (this episode).
  int64_t detours() const { return detours_; }

 private:
  bool plan_robot(int i);
  void update_distances(int i);
  void recompute_detour(int i);

  std::shared_ptr<const GridMap> map_;
  int n_;
  DistanceCache cache_;
  Rng rng_;
  int64_t detours_ = 0;

  // Per robot.
  std::vector<int32_t> goal_;               // goal of the current table
  std::vector<const int32_t*> dist_;        // table in use (cache or detour_)
  std::vector<std::vector<int32_t>> detour_;  // tables around done robots
  std::vector<uint8_t> stranded_;           // done robots cut it off from its goal
  std::vector<int32_t> elapsed_;            // steps since the last goal
  std::vector<double> tie_;                 // tie-breaker in [0, 1)
  std::vector<double> priority_;            // elapsed + tie-breaker
  std::vector<int32_t> order_;              // robots not done, by priority
  const int32_t* pos_ = nullptr;            // the current step's positions
  int32_t* next_ = nullptr;                 // the current step's output
  // Per node.
  std::vector<int32_t> occ_now_, occ_next_;
  std::vector<uint8_t> blocked_;  // a done robot stands here
  std::vector<int32_t> queue_;    // BFS scratch
};

// PIBT rolled out step by step until every robot is on its goal. Fails
// (solved = false, with the reason in message) when limits.max_steps steps
// pass or the time limit is hit (then timed_out = true); the partial plan is
// returned either way. nodes_expanded counts steps. Throws
// std::invalid_argument for a malformed task (sizes, nodes off the map,
// shared starts or goals).
class PibtPlanner final : public Planner {
 public:
  explicit PibtPlanner(uint64_t seed = 0) : seed_(seed) {}
  std::string name() const override { return "pibt"; }
  PlanResult solve(std::shared_ptr<const GridMap> map, const Task& task,
                   const PlannerLimits& limits) override;

 private:
  uint64_t seed_;
};

}  // namespace gp
