// The parts of PibtStepper forced by the simulator's goal rule (a robot on
// its goal is done and never moves again): distance tables kept exact around
// done robots, and the check that a robot may step onto its goal.

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "planners/pibt.h"  // PibtStepper; this file holds part of its members

namespace gp {

// ------------------------------------------------------------ distance tables

void PibtStepper::add_obstacle(int node) {
  blocked_[node] = 1;
  for (const int i : order_) repair(i, node);
}

// Keeps robot i's table exact after `node` became blocked. Only nodes whose
// every shortest path ran through `node` change; they are found layer by
// layer (a node is affected when no unaffected neighbour one step closer is
// left) and re-solved by Dijkstra from the unaffected nodes around them.
void PibtStepper::repair(int i, int node) {
  const int32_t* next = map_->next_table();
  const int32_t* d = dist_[i];
  const int32_t dv = d[node];
  if (dv >= kUnreachable) return;
  // affected_: 1 = queued, 2 = affected.
  const auto supported = [&](const int32_t* t, int u) {
    for (int a = 1; a < kNumActions; ++a) {
      const int w = next[u * kNumActions + a];
      if (w >= 0 && !blocked_[w] && affected_[w] != 2 && t[w] == t[u] - 1) return true;
    }
    return false;
  };
  bool changes = false;
  for (int a = 1; a < kNumActions && !changes; ++a) {
    const int u = next[node * kNumActions + a];
    changes = u >= 0 && !blocked_[u] && d[u] == dv + 1 && !supported(d, u);
  }
  if (!changes) return;
  ++repairs_;
  retabled_[i] = 1;
  if (!owns_[i]) {
    own_[i].assign(d, d + map_->num_nodes());  // allocates once per robot
    dist_[i] = own_[i].data();
    owns_[i] = 1;
  }
  int32_t* t = own_[i].data();

  queue_.clear();
  for (int a = 1; a < kNumActions; ++a) {
    const int u = next[node * kNumActions + a];
    if (u >= 0 && !blocked_[u] && t[u] == dv + 1) {
      affected_[u] = 1;
      queue_.push_back(u);
    }
  }
  for (size_t head = 0; head < queue_.size(); ++head) {  // FIFO = layer by layer
    const int u = queue_[head];
    if (supported(t, u)) continue;
    affected_[u] = 2;
    for (int a = 1; a < kNumActions; ++a) {
      const int x = next[u * kNumActions + a];
      if (x >= 0 && !blocked_[x] && !affected_[x] && t[x] == t[u] + 1) {
        affected_[x] = 1;
        queue_.push_back(x);
      }
    }
  }
  // Seeds: affected nodes next to unaffected ones, at their new distance.
  seeds_.clear();
  for (const int u : queue_) {
    if (affected_[u] != 2) continue;
    int32_t best = kUnreachable;
    for (int a = 1; a < kNumActions; ++a) {
      const int w = next[u * kNumActions + a];
      if (w >= 0 && !blocked_[w] && affected_[w] != 2 && t[w] < kUnreachable)
        best = std::min(best, t[w] + 1);
    }
    t[u] = best;
    if (best < kUnreachable) seeds_.emplace_back(best, u);
  }
  t[node] = kUnreachable;
  // Unit edges: a FIFO merged with the sorted seeds pops nodes in order of
  // distance, as Dijkstra would.
  std::sort(seeds_.begin(), seeds_.end());
  fifo_.clear();
  size_t seed = 0, head = 0;
  while (seed < seeds_.size() || head < fifo_.size()) {
    int u;
    if (head < fifo_.size() && (seed == seeds_.size() || t[fifo_[head]] <= seeds_[seed].first)) {
      u = fifo_[head++];
    } else {
      const auto [du, v] = seeds_[seed++];
      if (du != t[v]) continue;  // improved meanwhile; already in the FIFO
      u = v;
    }
    for (int a = 1; a < kNumActions; ++a) {
      const int x = next[u * kNumActions + a];
      if (x >= 0 && affected_[x] == 2 && t[u] + 1 < t[x]) {
        t[x] = t[u] + 1;
        fifo_.push_back(x);
      }
    }
  }
  for (const int u : queue_) affected_[u] = 0;
}

// ------------------------------------------------------------ goal safety

// Splits the floor minus done robots, arriving robots and `cut` into the
// components of cut's open neighbours nb[0..m-1]: one BFS per neighbour, run
// in lockstep, merging when they meet, and stopping once every component but
// at most one is fully explored (so the cost is the size of the small
// pieces, not of the floor). Afterwards piece_of() names a node's component;
// returns the number of components.
int PibtStepper::split_at(int cut, const int* nb, int m) {
  const int32_t* next = map_->next_table();
  if (next_label_ > std::numeric_limits<int32_t>::max() - 8) {
    std::fill(label_.begin(), label_.end(), -1);
    next_label_ = 0;
  }
  label_base_ = next_label_;
  next_label_ += m;
  const auto find = [&](int k) {
    while (piece_[k] != k) k = piece_[k];
    return k;
  };
  for (int k = 0; k < m; ++k) {
    piece_[k] = k;
    fronts_[k].clear();
    fronts_[k].push_back(nb[k]);
    heads_[k] = 0;
    label_[nb[k]] = label_base_ + k;
  }
  for (;;) {
    // Components still growing; stop when at most one is.
    int roots = 0, growing = 0, big = -1;
    for (int k = 0; k < m; ++k) {
      if (find(k) != k) continue;
      ++roots;
      bool open = false;
      for (int j = 0; j < m; ++j) open = open || (find(j) == k && heads_[j] < fronts_[j].size());
      if (open) {
        ++growing;
        big = k;
      }
    }
    if (roots == 1 || growing <= 1) {
      big_piece_ = growing == 1 ? big : -1;
      return roots;
    }
    for (int k = 0; k < m; ++k) {  // one node of every front
      if (heads_[k] >= fronts_[k].size()) continue;
      const int v = fronts_[k][heads_[k]++];
      for (int a = 1; a < kNumActions; ++a) {
        const int u = next[v * kNumActions + a];
        if (u < 0 || u == cut || blocked_[u] || arriving_[u]) continue;
        if (label_[u] < label_base_) {
          label_[u] = label_base_ + k;
          fronts_[k].push_back(u);
        } else {
          const int a1 = find(k), a2 = find(label_[u] - label_base_);
          if (a1 != a2) piece_[std::max(a1, a2)] = std::min(a1, a2);
        }
      }
    }
  }
}

// The component of node u after split_at(): unexplored nodes belong to the
// one component still growing (or to none when all were explored).
int PibtStepper::piece_of(int u) const {
  if (label_[u] < label_base_) return big_piece_;
  int k = label_[u] - label_base_;
  while (piece_[k] != k) k = piece_[k];
  return k;
}

// Would robot i arriving on its goal turn the corridor that starts at its
// goal's neighbour `from` into a dead end whose robots can no longer all
// finish? In a corridor robots keep their order, and a robot can never pass
// its own goal (it would be done there). So a robot whose goal lies towards
// the mouth is confined to the corridor, and so is everyone behind it: they
// must then have goals in the corridor, in the order they stand. Returns a
// robot that could no longer finish, or -1.
int PibtStepper::stub_blocks(int i, int from) {
  const int32_t* next = map_->next_table();
  const int g = goal_[i];
  const auto open = [&](int u) { return u >= 0 && u != g && !blocked_[u] && !arriving_[u]; };
  stub_.clear();
  int prev = g, cur = from, mouth = -1;
  while (static_cast<int>(stub_.size()) < map_->num_nodes()) {
    int ways = 0, way = -1;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = next[cur * kNumActions + a];
      if (u != prev && open(u)) {
        ++ways;
        way = u;
      }
    }
    if (ways >= 2) {  // a junction: the corridor's mouth
      mouth = cur;
      break;
    }
    stub_index_[cur] = static_cast<int32_t>(stub_.size());
    stub_.push_back(cur);
    if (ways == 0 || way == from) break;  // the far end is closed too
    prev = cur;
    cur = way;
  }
  const int32_t length = static_cast<int32_t>(stub_.size());
  constexpr int32_t kBeyond = std::numeric_limits<int32_t>::max();
  int32_t last = -1;
  bool ordered = true;  // targets so far strictly increase and stay in the corridor
  int blocks = -1;      // a robot it walls off
  // A robot standing on the goal now will be pushed off, maybe to the very
  // end of this corridor: count it there (position -1).
  for (int32_t at = -1; at < length && blocks < 0; ++at) {
    const int v = at < 0 ? g : stub_[at];
    const int j = occ_now_[v];
    if (j < 0 || j == i || blocked_[v] || arriving_[goal_[j]]) continue;
    const int gj = goal_[j];
    const int32_t target = stub_index_[gj] >= 0 ? stub_index_[gj] : gj == mouth ? length : kBeyond;
    ordered = ordered && target != kBeyond && target > last;
    last = target;
    const bool confined = mouth < 0 || (target != kBeyond && target > at);
    if (confined && !ordered) blocks = j;
    // Robots still outside that must come in to a goal before j's can never
    // get past j.
    for (int32_t b = 0; confined && b <= target && b < length && blocks < 0; ++b) {
      const int k = goal_owner_[stub_[b]];
      if (k >= 0 && k != i && k != j && !blocked_[pos_[k]] && stub_index_[pos_[k]] < 0 &&
          pos_[k] != g)
        blocks = k;
    }
  }
  for (const int v : stub_) stub_index_[v] = -1;
  return blocks;
}

// Does every route of robot k to its goal, around the done robots, pass the
// node robot i stands on? Then robot i waiting where it is holds k up as
// surely as parking would wall it off.
bool PibtStepper::stands_in_the_way(int i, int k) {
  if (k < 0) return false;
  const int from = pos_[k], to = goal_[k], cut = pos_[i];
  if (from == cut || to == cut) return true;
  if (++way_stamp_ == 0) {  // wrapped: start the stamps again
    std::fill(way_seen_.begin(), way_seen_.end(), 0);
    way_stamp_ = 1;
  }
  const int32_t* next = map_->next_table();
  queue_.clear();
  queue_.push_back(from);
  way_seen_[from] = way_stamp_;
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int v = queue_[head];
    if (v == to) return false;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = next[v * kNumActions + a];
      if (u < 0 || u == cut || blocked_[u] || way_seen_[u] == way_stamp_) continue;
      way_seen_[u] = way_stamp_;
      queue_.push_back(u);
    }
  }
  return true;
}

// True unless robot i stepping onto its goal now would cut another robot
// (not done, not arriving, not already walled off) off from its goal; that
// robot, when false, is protects_[i].
bool PibtStepper::goal_is_safe(int i) {
  const int arrivals = static_cast<int>(arrivals_.size());
  if (safe_step_[i] == step_ && safe_at_[i] == arrivals) return safe_[i];
  safe_step_[i] = step_;
  safe_at_[i] = arrivals;
  safe_[i] = 1;
  protects_[i] = -1;
  const int g = goal_[i];
  const int32_t* next = map_->next_table() + g * kNumActions;
  int nb[kNumActions];
  int m = 0;
  for (int a = 1; a < kNumActions; ++a) {
    const int u = next[a];
    if (u >= 0 && !blocked_[u] && !arriving_[u]) nb[m++] = u;
  }
  if (m <= 1) return true;  // a dead end cuts nothing off
  for (int k = 0; k < m; ++k) {
    protects_[i] = stub_blocks(i, nb[k]);
    if (protects_[i] >= 0) {
      safe_[i] = 0;
      return false;
    }
  }
  if (split_at(g, nb, m) == 1) return true;  // not a cut vertex
  const auto comp = [&](int u) { return piece_of(u); };
  // Choosing the protected robot (update_priorities under a protected-stall
  // limit), every robot cut off is looked at, and the one that came closer
  // to its goal most recently is the one protected; planning needs only the
  // answer.
  const bool all = choosing_protected_;
  for (int j = 0; j < n_; ++j) {
    const int pj = pos_[j], gj = goal_[j];
    if (j == i || blocked_[pj] || arriving_[gj] || dist_[j][pj] >= kUnreachable) continue;
    bool ok = comp(pj) == comp(gj);
    if (pj == g) {  // it stands on the goal now and may step off to any neighbour
      ok = true;
      for (int k = 0; k < m; ++k) ok = ok && comp(nb[k]) == comp(gj);
    }
    if (ok) continue;
    safe_[i] = 0;
    if (protects_[i] < 0 || waiting_[j] < waiting_[protects_[i]]) protects_[i] = j;
    if (!all) return false;
  }
  return safe_[i] != 0;
}

// Robot i has no move but onto its goal: every other neighbour of its node is
// a wall, a done robot or a robot standing there (occ_now_, during
// update_priorities).
bool PibtStepper::trapped(int i) const {
  const int32_t* next = map_->next_table() + pos_[i] * kNumActions;
  for (int a = 1; a < kNumActions; ++a) {
    const int u = next[a];
    if (u >= 0 && u != goal_[i] && !blocked_[u] && occ_now_[u] < 0) return false;
  }
  return true;
}

// ------------------------------------------------------------ joint arrivals

void PibtStepper::begin_arrivals(const int32_t* positions) {
  end_arrivals();
  pos_ = positions;
  ++step_;  // goal_is_safe's answers of step() counted that step's own arrivals
  for (int i = 0; i < n_; ++i) occ_now_[positions[i]] = i;
}

bool PibtStepper::arrival_fits(int i) {
  if (pos_ == nullptr) throw std::logic_error("PibtStepper::arrival_fits before begin_arrivals");
  return arrivals_.empty() || yielding_[i] || goal_is_safe(i);
}

void PibtStepper::note_arrival(int i) {
  const int g = goal_[i];
  if (arriving_[g]) return;
  arriving_[g] = 1;
  arrivals_.push_back(g);
}

void PibtStepper::end_arrivals() {
  for (const int u : arrivals_) arriving_[u] = 0;
  arrivals_.clear();
  if (pos_ != nullptr)
    for (int i = 0; i < n_; ++i) occ_now_[pos_[i]] = -1;
  pos_ = nullptr;
}

}  // namespace gp
