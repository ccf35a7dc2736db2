#pragma once
// Space-time A* for one robot against the paths of others, the low level of
// the plan refiner (planners/plan_refiner.h) and of prioritised planning
// (planners/prioritized.h). A path avoids vertex and swap conflicts with
// every reserved path, treats a robot that has finished (on its goal for
// good) as an obstacle from then on, and ends on its goal only once no
// other path passes there later. Under the stay rule it never touches its
// goal before its end.

#include <cstdint>
#include <limits>
#include <vector>

#include "planners/cbs_constraints.h"  // cbs::Deadline
#include "warehouse/grid_map.h"

namespace gp {

// Every reserved path's nodes over time (steps 0..horizon), and where
// finished robots stay for good.
class Reservations {
 public:
  static constexpr int32_t kFree = -1;

  Reservations(int nodes, int horizon);

  int horizon() const { return horizon_; }
  // The robot on v at step t (kFree for none), including finished ones.
  int32_t occupant(int v, int t) const {
    const int32_t r = at_[index(v, t)];
    return r != kFree || t < parked_from_[v] ? r : parked_by_[v];
  }
  // The last step at which a path is on v before it ends (a finished
  // robot's stay not counted), -1 when none is.
  int last_visit(int v) const;

  // `path` has at most horizon + 1 nodes; its robot stays on the last.
  void add(int robot, const std::vector<int32_t>& path);
  void remove(const std::vector<int32_t>& path);
  // Every path removed.
  void clear();

 private:
  static constexpr int32_t kNever = std::numeric_limits<int32_t>::max();
  size_t index(int v, int t) const {
    return static_cast<size_t>(t) * static_cast<size_t>(nodes_) + static_cast<size_t>(v);
  }
  int nodes_, horizon_;
  std::vector<int32_t> at_, parked_from_, parked_by_;
};

class SpaceTimeSearch {
 public:
  SpaceTimeSearch(const GridMap& map, int horizon);

  // The cheapest path from `start` ending on `goal` for good, costing at
  // most `bound` steps and within the horizon; empty when there is none, or
  // when `deadline` (optional) expired first. `dist`: distances to `goal`.
  std::vector<int32_t> find(int robot, int start, int goal, const std::vector<int32_t>& dist,
                            const Reservations& res, bool stay_rule, int64_t bound,
                            cbs::Deadline* deadline = nullptr);
  // Nodes expanded over every find().
  int64_t expanded() const { return expanded_; }

 private:
  size_t index(int v, int t) const {
    return static_cast<size_t>(t) * static_cast<size_t>(map_.num_nodes()) + static_cast<size_t>(v);
  }
  const GridMap& map_;
  int horizon_;
  std::vector<uint32_t> stamp_;
  std::vector<int32_t> parent_;
  uint32_t round_ = 0;
  int64_t expanded_ = 0;
};

}  // namespace gp
