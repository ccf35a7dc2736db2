#pragma once
// The low level of CBS: one robot's optimal path under its constraints
// (space-time A*), and the MDD of all its optimal paths. Internal to CBS.

#include <cstdint>
#include <vector>

#include "planners/cbs_constraints.h"
#include "planners/distance_table.h"

namespace gp::cbs {

struct SearchProblem {
  int start = 0;
  int goal = 0;
  const std::vector<int32_t>* h = nullptr;  // BFS distances to goal
  const ConstraintTable* constraints = nullptr;
  const ConflictAvoidanceTable* cat = nullptr;  // may be null
  int min_cost = 0;  // a known lower bound on the cost (for example the parent's)
  int max_t = 0;     // paths longer than this are not considered
};

class SpaceTimeAStar {
 public:
  explicit SpaceTimeAStar(const GridMap& map) : map_(map) {}

  // An optimal path (fewest steps; among those, fewest CAT conflicts).
  // Returns false when there is none within max_t or the deadline passed.
  bool search(const SearchProblem& p, Deadline& deadline, Path& out);
  int64_t expanded() const { return expanded_; }

 private:
  struct Node {
    int32_t v, t, conflicts, parent;
  };
  // Heap entries: (f, conflicts, -t) packed into one key, smallest first.
  struct Entry {
    uint64_t key;
    int32_t node;
  };
  const GridMap& map_;
  std::vector<Node> nodes_;
  std::vector<Entry> heap_;
  // Dense visited table over (capped time, node), cleared by a generation stamp.
  std::vector<uint32_t> stamp_;
  std::vector<int32_t> slot_;
  uint32_t generation_ = 0;
  int64_t expanded_ = 0;
};

// Multi-valued decision diagram: levels[t] holds the nodes that some path of
// exactly `cost` steps under the constraints visits at time t (sorted).
struct Mdd {
  std::vector<std::vector<int32_t>> levels;
  bool single(int t, int v) const {
    return t < static_cast<int>(levels.size()) && levels[t].size() == 1 && levels[t][0] == v;
  }
};

// Builds the MDD of `p` for paths of `cost` steps; false if there is no such path.
bool build_mdd(const GridMap& map, const SearchProblem& p, int cost, Mdd& out);

}  // namespace gp::cbs
