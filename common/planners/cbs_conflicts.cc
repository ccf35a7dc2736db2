#include "planners/cbs_conflicts.h"

#include <algorithm>
#include <map>
#include <set>

namespace gp::cbs {
namespace {

int32_t at(const Path& p, int t) { return p[std::min<size_t>(t, p.size() - 1)]; }

// Exact minimum vertex cover by branching on a vertex of highest degree:
// either it is in the cover, or all its neighbours are. `budget` bounds the
// branching work; returns -1 if it ran out.
int exact_cover(std::vector<std::pair<int, int>> edges, int best, int& budget) {
  if (edges.empty()) return 0;
  if (best <= 0 || --budget < 0) return best <= 0 ? 1 : -1;
  std::map<int, std::vector<int>> adj;
  for (auto [x, y] : edges) {
    adj[x].push_back(y);
    adj[y].push_back(x);
  }
  int pick = edges.front().first;
  for (const auto& [v, nbrs] : adj) {
    if (nbrs.size() > adj[pick].size()) pick = v;
  }
  const auto without = [&](const std::set<int>& removed) {
    std::vector<std::pair<int, int>> rest;
    for (auto e : edges) {
      if (!removed.count(e.first) && !removed.count(e.second)) rest.push_back(e);
    }
    return rest;
  };
  // Branch 1: take `pick`.
  int r1 = exact_cover(without({pick}), best - 1, budget);
  if (r1 < 0) return -1;
  int result = std::min(best, 1 + r1);
  // Branch 2: take all neighbours of `pick`.
  const std::set<int> nbrs(adj[pick].begin(), adj[pick].end());
  const int k = static_cast<int>(nbrs.size());
  if (k < result) {
    const int r2 = exact_cover(without(nbrs), result - k, budget);
    if (r2 < 0) return -1;
    result = std::min(result, k + r2);
  }
  return result;
}

}  // namespace

void find_conflicts(int i, const Path& pi, int j, const Path& pj, int max_per_pair,
                    std::vector<Conflict>& out) {
  const int ti = static_cast<int>(pi.size()) - 1, tj = static_cast<int>(pj.size()) - 1;
  const int end = std::max(ti, tj);
  int found = 0;
  for (int t = 0; t <= end && found < max_per_pair; ++t) {
    const int32_t a = at(pi, t), b = at(pj, t);
    if (a == b) {
      if (t >= ti) {
        out.push_back({ConflictType::kTarget, Cardinality::kUnknown, i, j, a, a, t});
      } else if (t >= tj) {
        out.push_back({ConflictType::kTarget, Cardinality::kUnknown, j, i, a, a, t});
      } else {
        out.push_back({ConflictType::kVertex, Cardinality::kUnknown, i, j, a, a, t});
      }
      ++found;
      continue;
    }
    if (t < end) {
      const int32_t a2 = at(pi, t + 1), b2 = at(pj, t + 1);
      if (a == b2 && b == a2) {
        out.push_back({ConflictType::kEdge, Cardinality::kUnknown, i, j, a, a2, t + 1});
        ++found;
      }
    }
  }
}

void split(const Conflict& c, Constraint& for_a, Constraint& for_b) {
  switch (c.type) {
    case ConflictType::kVertex:
      for_a = {ConstraintKind::kVertex, c.a, c.v, c.v, c.t};
      for_b = {ConstraintKind::kVertex, c.b, c.v, c.v, c.t};
      break;
    case ConflictType::kEdge:
      for_a = {ConstraintKind::kEdge, c.a, c.v, c.u, c.t};
      for_b = {ConstraintKind::kEdge, c.b, c.u, c.v, c.t};
      break;
    case ConflictType::kTarget:
      // Either a arrives after t (it may not be on its goal at t), or b keeps
      // off a's goal from t on.
      for_a = {ConstraintKind::kVertex, c.a, c.v, c.v, c.t};
      for_b = {ConstraintKind::kAvoidFrom, c.b, c.v, c.v, c.t};
      break;
  }
}

int vertex_cover_bound(std::vector<std::pair<int, int>> edges) {
  for (auto& e : edges) {
    if (e.first > e.second) std::swap(e.first, e.second);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  if (edges.empty()) return 0;
  // A maximal matching: its size is a lower bound, twice it an upper bound.
  std::set<int> matched;
  int matching = 0;
  for (auto [x, y] : edges) {
    if (!matched.count(x) && !matched.count(y)) {
      matched.insert(x);
      matched.insert(y);
      ++matching;
    }
  }
  if (edges.size() > 64) return matching;
  int budget = 20000;
  const int exact = exact_cover(edges, 2 * matching, budget);
  return exact < 0 ? matching : exact;
}

}  // namespace gp::cbs
