#include "planners/cbs_low_level.h"

#include <algorithm>

namespace gp::cbs {

bool SpaceTimeAStar::search(const SearchProblem& p, Deadline& deadline, Path& out) {
  const std::vector<int32_t>& h = *p.h;
  const ConstraintTable& ct = *p.constraints;
  const int num_nodes = map_.num_nodes();
  nodes_.clear();
  heap_.clear();
  if (h[p.start] >= kUnreachable) return false;
  if (p.start == p.goal) {
    if (!ct.may_finish_at(0)) return false;  // done on arrival: it can never leave
    out.assign(1, p.start);
    return true;
  }
  // Once past every constraint the search is time-independent, so states
  // later than that share one time slot (arriving earlier dominates).
  const int freeze = std::min(std::max(ct.horizon(), ct.earliest_finish()), p.max_t);
  const size_t table = static_cast<size_t>(freeze + 2) * num_nodes;
  if (stamp_.size() < table) {
    stamp_.assign(table, 0);
    slot_.resize(table);
    generation_ = 0;
  }
  if (++generation_ == 0) {  // wrapped: clear once every 2^32 searches
    std::fill(stamp_.begin(), stamp_.end(), 0);
    generation_ = 1;
  }
  const auto cell = [&](int v, int t) {
    return static_cast<size_t>(std::min(t, freeze + 1)) * num_nodes + v;
  };
  constexpr uint64_t kField = (uint64_t{1} << 21) - 1;
  const auto push = [&](int v, int t, int conflicts, int parent) {
    const size_t c = cell(v, t);
    if (stamp_[c] == generation_) {
      const Node& old = nodes_[slot_[c]];
      if (old.t < t || (old.t == t && old.conflicts <= conflicts)) return;
    }
    stamp_[c] = generation_;
    slot_[c] = static_cast<int32_t>(nodes_.size());
    nodes_.push_back({v, t, conflicts, parent});
    const uint64_t f = static_cast<uint64_t>(t + h[v]);
    const uint64_t key = (f << 42) | (std::min<uint64_t>(conflicts, kField) << 21) |
                         (kField - static_cast<uint64_t>(t));
    heap_.push_back({key, slot_[c]});
    std::push_heap(heap_.begin(), heap_.end(),
                   [](const Entry& a, const Entry& b) { return a.key > b.key; });
  };

  push(p.start, 0, 0, -1);
  while (!heap_.empty()) {
    if (deadline.expired()) return false;
    std::pop_heap(heap_.begin(), heap_.end(),
                  [](const Entry& a, const Entry& b) { return a.key > b.key; });
    const int32_t idx = heap_.back().node;
    heap_.pop_back();
    const Node cur = nodes_[idx];
    if (slot_[cell(cur.v, cur.t)] != idx) continue;  // superseded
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
      if (u < 0 || nt + h[u] > p.max_t) continue;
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
