#pragma once
// Conflicts between two robots' paths (robots rest on their goal after their
// path ends), how CBS classifies them, and the CG heuristic. Internal to CBS.

#include <cstdint>
#include <vector>

#include "planners/cbs_constraints.h"

namespace gp::cbs {

enum class ConflictType : uint8_t {
  kVertex,  // a and b both at v at time t
  kEdge,    // a moves v -> u and b moves u -> v, arriving at time t
  kTarget,  // a rests on its goal v since before t; b is at v at time t
};

// Ordered so that a smaller value is resolved first.
enum class Cardinality : uint8_t {
  kCardinal = 0,
  kSemiCardinal = 1,
  kNonCardinal = 2,
  kUnknown = 3
};

struct Conflict {
  ConflictType type;
  Cardinality cardinality;
  int32_t a, b;
  int32_t v, u;
  int32_t t;
};

// Appends the conflicts between the paths of robots i and j (at most
// `max_per_pair`, earliest first).
void find_conflicts(int i, const Path& pi, int j, const Path& pj, int max_per_pair,
                    std::vector<Conflict>& out);

// The two constraints that split a conflict (one child each).
void split(const Conflict& c, Constraint& for_a, Constraint& for_b);

// Size of a minimum vertex cover of the graph on robots whose edges are the
// given pairs: exact for small graphs, a matching lower bound otherwise.
// Either is an admissible heuristic for the cost still to come.
int vertex_cover_bound(std::vector<std::pair<int, int>> edges);

}  // namespace gp::cbs
