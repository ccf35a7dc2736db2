#include "planners/cbs_low_level.h"

#include <algorithm>
#include <unordered_map>

namespace gp::cbs {

bool SpaceTimeAStar::search(const SearchProblem& p, Deadline& deadline, Path& out) {
  const std::vector<int32_t>& h = *p.h;
  const ConstraintTable& ct = *p.constraints;
  nodes_.clear();
  heap_.clear();
  if (h[p.start] >= kUnreachable) return false;
  // Once past every constraint the search is time-independent, so states
  // later than that are keyed by node alone (waiting longer cannot help).
  const int freeze = std::max(ct.horizon(), ct.earliest_finish());
  std::unordered_map<uint64_t, int32_t> seen;
  seen.reserve(1024);
  const auto key = [&](int v, int t) {
    const int tt = std::min(t, freeze + 1);
    return static_cast<uint64_t>(tt) * map_.num_nodes() + v;
  };
  const auto f_of = [&](const Node& n) { return n.t + h[n.v]; };
  // Min-heap on (f, conflicts, -t).
  const auto worse = [&](int32_t a, int32_t b) {
    const Node &x = nodes_[a], &y = nodes_[b];
    const int fx = f_of(x), fy = f_of(y);
    if (fx != fy) return fx > fy;
    if (x.conflicts != y.conflicts) return x.conflicts > y.conflicts;
    return x.t < y.t;
  };
  const auto push = [&](int v, int t, int conflicts, int parent) {
    const uint64_t k = key(v, t);
    auto [it, fresh] = seen.emplace(k, static_cast<int32_t>(nodes_.size()));
    if (!fresh) {
      Node& old = nodes_[it->second];
      // Same key: equal t before the freeze; after it, keep the earlier t.
      if (old.t < t || (old.t == t && old.conflicts <= conflicts)) return;
      it->second = static_cast<int32_t>(nodes_.size());
    }
    nodes_.push_back({v, t, conflicts, parent});
    heap_.push_back(static_cast<int32_t>(nodes_.size()) - 1);
    std::push_heap(heap_.begin(), heap_.end(), worse);
  };

  if (p.start == p.goal) {
    if (!ct.may_finish_at(0)) return false;  // done on arrival: it can never leave
    out.assign(1, p.start);
    return true;
  }
  push(p.start, 0, 0, -1);
  while (!heap_.empty()) {
    if (deadline.expired()) return false;
    std::pop_heap(heap_.begin(), heap_.end(), worse);
    const int32_t idx = heap_.back();
    heap_.pop_back();
    const Node cur = nodes_[idx];
    if (seen[key(cur.v, cur.t)] != idx) continue;  // superseded
    ++expanded_;
    if (cur.v == p.goal) {
      out.resize(cur.t + 1);
      for (int32_t i = idx; i >= 0; i = nodes_[i].parent) out[nodes_[i].t] = nodes_[i].v;
      return true;
    }
    const int nt = cur.t + 1;
    if (nt > p.max_t) continue;
    for (int a = 0; a < kNumActions; ++a) {
      const int u = map_.next(cur.v, a);
      if (u < 0 || h[u] >= kUnreachable) continue;
      if (nt + h[u] > p.max_t) continue;
      if (ct.vertex_blocked(u, nt) || ct.edge_blocked(cur.v, u, nt)) continue;
      // Entering the goal ends the path (the robot is done there), which is
      // only allowed after the last constraint on the goal.
      if (u == p.goal && !ct.may_finish_at(nt)) continue;
      const int c = cur.conflicts + (p.cat ? p.cat->count(u, nt) : 0);
      push(u, nt, c, idx);
    }
  }
  return false;
}

bool build_mdd(const GridMap& map, const SearchProblem& p, int cost, Mdd& out) {
  const std::vector<int32_t>& h = *p.h;
  const ConstraintTable& ct = *p.constraints;
  out.levels.assign(cost + 1, {});
  if (h[p.start] > cost) return false;
  out.levels[0] = {p.start};
  if (cost == 0) return p.start == p.goal && ct.may_finish_at(0);
  std::vector<int32_t> next;
  for (int t = 0; t < cost; ++t) {
    next.clear();
    for (int v : out.levels[t]) {
      for (int a = 0; a < kNumActions; ++a) {
        const int u = map.next(v, a);
        if (u < 0 || t + 1 + h[u] > cost) continue;
        if (ct.vertex_blocked(u, t + 1) || ct.edge_blocked(v, u, t + 1)) continue;
        if (u == p.goal && t + 1 < cost) continue;  // the goal ends the path
        if (t + 1 == cost && (u != p.goal || !ct.may_finish_at(cost))) continue;
        next.push_back(u);
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    if (next.empty()) return false;
    out.levels[t + 1] = next;
  }
  // Backward pass: keep nodes that lead to the goal at time `cost`.
  for (int t = cost - 1; t >= 0; --t) {
    const std::vector<int32_t>& later = out.levels[t + 1];
    std::vector<int32_t> kept;
    for (int v : out.levels[t]) {
      for (int a = 0; a < kNumActions; ++a) {
        const int u = map.next(v, a);
        if (u >= 0 && std::binary_search(later.begin(), later.end(), u) &&
            !ct.edge_blocked(v, u, t + 1)) {
          kept.push_back(v);
          break;
        }
      }
    }
    if (kept.empty()) return false;
    out.levels[t] = std::move(kept);
  }
  return true;
}

}  // namespace gp::cbs
