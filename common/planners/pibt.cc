#include "planners/pibt.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "util/rng.h"

namespace gp {

// Robots this close to a goal that is not safe yet yield (see pibt.h); a few
// steps of warning let a robot let others overtake it before it is deep in
// its goal's corridor.
constexpr int kYieldRadius = 3;
// A robot that has not come closer to its goal for this many steps draws a new
// tie-breaker, and again after each as many more (see pibt.h).
constexpr int kStallSteps = 16;

PibtStepper::PibtStepper(std::shared_ptr<const GridMap> map, int num_robots)
    : map_(std::move(map)), n_(num_robots), cache_(map_) {
  if (n_ < 0) throw std::invalid_argument("PibtStepper: negative number of robots");
  const int nodes = map_->num_nodes();
  goal_.assign(n_, -1);
  dist_.assign(n_, nullptr);
  own_.resize(n_);
  owns_.assign(n_, 0);
  was_done_.assign(n_, 0);
  newly_done_.reserve(n_);
  new_goal_.assign(n_, 0);
  yielding_.assign(n_, 0);
  held_for_.assign(n_, 0);
  held_.assign(n_, 0);
  elapsed_.assign(n_, 0);
  tie_.assign(n_, 0.0);
  best_.assign(n_, 0);
  stall_.assign(n_, 0);
  closest_.assign(n_, 0);
  waiting_.assign(n_, 0);
  retabled_.assign(n_, 0);
  redrawn_.assign(n_, 0);
  priority_.assign(n_, 0.0);
  float_priority_.assign(n_, 0.0f);
  order_.reserve(n_);
  safe_step_.assign(n_, -1);
  safe_at_.assign(n_, -1);
  safe_.assign(n_, 0);
  protects_.assign(n_, -1);
  occ_now_.assign(nodes, -1);
  occ_next_.assign(nodes, -1);
  blocked_.assign(nodes, 0);
  arriving_.assign(nodes, 0);
  arrivals_.reserve(n_);
  affected_.assign(nodes, 0);
  label_.assign(nodes, -1);
  for (auto& f : fronts_) f.reserve(nodes);
  stub_index_.assign(nodes, -1);
  goal_owner_.assign(nodes, -1);
  stub_.reserve(nodes);
  queue_.reserve(nodes);
  way_seen_.assign(nodes, 0);
  seeds_.reserve(nodes);
  fifo_.reserve(nodes);
}

void PibtStepper::set_hold_limits(HoldLimits limits) {
  if (limits.patience < 0 || limits.protected_stall < 0)
    throw std::invalid_argument("PibtStepper: negative hold limit");
  hold_limits_ = limits;
}

void PibtStepper::reset(const int32_t* goals, uint64_t seed) {
  rng_.reseed(seed);
  repairs_ = holds_ = 0;
  step_ = 0;
  tables_updated_ = false;
  priorities_updated_ = false;
  for (int i = 0; i < n_; ++i) {
    if (goal_[i] >= 0 && goal_owner_[goal_[i]] == i) goal_owner_[goal_[i]] = -1;
  }
  for (int i = 0; i < n_; ++i) {
    goal_[i] = goals[i];
    goal_owner_[goals[i]] = i;
    dist_[i] = cache_.to(goals[i]).data();
    owns_[i] = 0;
    was_done_[i] = 0;
    yielding_[i] = 0;
    held_for_[i] = 0;
    held_[i] = 0;
    elapsed_[i] = 0;
    best_[i] = std::numeric_limits<int32_t>::max();
    stall_[i] = 0;
    closest_[i] = std::numeric_limits<int32_t>::max();
    waiting_[i] = 0;
    retabled_[i] = 0;
    redrawn_[i] = 0;
    tie_[i] = rng_.uniform();
    priority_[i] = tie_[i];
    float_priority_[i] = static_cast<float>(tie_[i]);
    safe_step_[i] = -1;
  }
  std::fill(blocked_.begin(), blocked_.end(), 0);
}

void PibtStepper::reset(const int32_t* goals, uint64_t seed, const float* ties) {
  reset(goals, seed);
  for (int i = 0; i < n_; ++i) {
    if (!(ties[i] >= 0.0f && ties[i] < 1.0f)) {
      throw std::invalid_argument("PibtStepper::reset: tie-breaker of robot " + std::to_string(i) +
                                  " is not in [0, 1)");
    }
    tie_[i] = priority_[i] = static_cast<double>(ties[i]);
    float_priority_[i] = ties[i];
  }
}

// ------------------------------------------------------------ PIBT

// Swap emulation (after Okumura's PIBT with swaps in LaCAM3, AAMAS 2024):
// would pushing k ahead of i end with k stuck where it wants to get back past
// i? Walks the corridor ahead as long as i gets closer to its goal and k has
// a single way on; a node with two ways on lets k step aside. Stuck means a
// dead end while i still wants on, or i arriving on its goal (it is then
// done for good) with k behind it and no way around.
bool PibtStepper::swap_required(int i, int k) const {
  const int32_t* next = map_->next_table();
  const int32_t *di = dist_[i], *dk = dist_[k];
  const auto ways_on = [&](int from, int back, int* way) {
    int ways = 0;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = next[from * kNumActions + a];
      if (u >= 0 && u != back && !blocked_[u] && !arriving_[u]) {
        ++ways;
        *way = u;
      }
    }
    return ways;
  };
  int pusher = pos_[i], puller = pos_[k];
  for (int guard = 0; di[puller] < di[pusher] && guard < map_->num_nodes(); ++guard) {
    int way = -1;
    const int ways = ways_on(puller, pusher, &way);
    if (ways >= 2) return false;
    if (ways == 0) return dk[pusher] < dk[puller];  // a dead end; i still wants on
    pusher = puller;
    puller = way;
  }
  int way = -1;
  return di[pusher] == 0 && dk[pusher] < dk[puller] && ways_on(puller, pusher, &way) == 0;
}

// Can i back away from k, pulling k along, until i reaches a node with a
// side way where the two can pass?
bool PibtStepper::swap_possible(int i, int k) const {
  const int32_t* next = map_->next_table();
  const int origin = pos_[k];
  int pusher = pos_[k], puller = pos_[i];
  for (int guard = 0; puller != origin && guard < map_->num_nodes(); ++guard) {
    int ways = 0, way = -1;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = next[puller * kNumActions + a];
      if (u >= 0 && u != pusher && !blocked_[u] && !arriving_[u]) {
        ++ways;
        way = u;
      }
    }
    if (ways >= 2) return true;
    if (ways == 0) return false;
    pusher = puller;
    puller = way;
  }
  return false;
}

bool PibtStepper::plan_robot(int i, int parent) {
  const int p = pos_[i];
  const int32_t* d = dist_[i];
  const int32_t* row = map_->next_table() + p * kNumActions;
  // A yielding robot that is pushed moves away from its goal, never closer.
  const bool backs_off = yielding_[i] && parent >= 0;
  int cand[kNumActions];
  double key[kNumActions];
  int count = 0;
  for (int a = 0; a < kNumActions; ++a) {
    const int u = row[a];
    if (u < 0) continue;
    const double k = backs_off     ? -d[u] + rng_.uniform()
                     : preference_ ? d[u] - 0.5 * preference_[i * kNumActions + a]
                                   : d[u] + rng_.uniform();
    int j = count++;
    for (; j > 0 && key[j - 1] > k; --j) {  // insertion sort, best first
      key[j] = key[j - 1];
      cand[j] = cand[j - 1];
    }
    key[j] = k;
    cand[j] = u;
  }
  // Swap emulation: if the robot on our best node would have to be pushed
  // into a dead end, back away instead (worst candidate first) and pull it.
  int partner = occ_now_[cand[0]];
  if (partner < 0 || partner == i || next_[partner] >= 0 || blocked_[pos_[partner]] ||
      !swap_required(i, partner) || !swap_possible(i, partner)) {
    partner = -1;
  } else {
    std::reverse(cand, cand + count);
  }
  int stuck = -1;  // a yielding robot we failed to push
  bool stay_deferred = false;
  for (int c = 0; c <= count; ++c) {
    if (c == count && !stay_deferred) break;
    const int u = c < count ? cand[c] : p;  // a deferred stay comes last
    if (u == p && stuck >= 0 && c < count) {
      stay_deferred = true;  // back off rather than wait behind it
      continue;
    }
    if (occ_next_[u] >= 0) continue;  // reserved (done robots reserve their own node)
    if (backs_off && d[u] < d[p]) continue;
    const int k = occ_now_[u];
    if (k >= 0 && k != i && next_[k] == p) continue;  // would swap with k
    const bool arrives = u == goal_[i] && u != p;
    if (arrives && !goal_is_safe(i)) continue;
    occ_next_[u] = i;
    next_[i] = u;
    // Priority inheritance: k must leave u; if it cannot, it stays on u
    // (reserving it) and we backtrack to our next candidate.
    if (k >= 0 && k != i && next_[k] < 0 && !plan_robot(k, i)) {
      if ((yielding_[k] || failed_on_yield_) && stuck < 0) stuck = k;
      continue;
    }
    if (arrives) {
      if (!goal_is_safe(i)) {  // arrivals decided meanwhile changed the answer
        occ_next_[u] = -1;     // k has left u; it stays free
        continue;
      }
      arriving_[u] = 1;
      arrivals_.push_back(u);
    }
    if (partner >= 0 && u != p && next_[partner] < 0 && occ_next_[p] < 0) pull(partner, p);
    if (partner < 0 && stuck >= 0 && yielding_[stuck] && u != p && occ_next_[p] < 0 &&
        p != goal_[stuck] && next_[stuck] == pos_[stuck]) {
      // We backed off: the yielding robot we could not push follows into our
      // node. Its own node becomes free (nobody has moved into it: that would
      // have made its push succeed).
      occ_next_[pos_[stuck]] = -1;
      next_[stuck] = p;
      occ_next_[p] = stuck;
    }
    return true;
  }
  occ_next_[p] = i;
  next_[i] = p;
  failed_on_yield_ = stuck >= 0;
  return false;
}

// Robot k, not decided yet, follows into node p, which its puller leaves.
void PibtStepper::pull(int k, int p) {
  if (p == goal_[k]) {
    if (!goal_is_safe(k)) return;
    arriving_[p] = 1;
    arrivals_.push_back(p);
  }
  occ_next_[p] = k;
  next_[k] = p;
}

void PibtStepper::update_tables(const int32_t* positions, const int32_t* goals,
                                const uint8_t* done) {
  if (tables_updated_) return;
  order_.clear();
  newly_done_.clear();
  for (int i = 0; i < n_; ++i) {
    const int p = positions[i];
    if (done[i]) {
      if (!was_done_[i]) newly_done_.push_back(i);
      was_done_[i] = 1;
      continue;
    }
    if (was_done_[i]) {  // not done any more: free its node (tables stay pessimistic)
      was_done_[i] = 0;
      blocked_[p] = 0;
    }
    new_goal_[i] = goals[i] != goal_[i];
    if (new_goal_[i]) {  // lifelong: the old goal was reached
      if (goal_owner_[goal_[i]] == i) goal_owner_[goal_[i]] = -1;
      goal_owner_[goals[i]] = i;
      goal_[i] = goals[i];
      dist_[i] = cache_.to(goals[i]).data();  // allocates only for a goal never seen
      owns_[i] = 0;
    }
    order_.push_back(i);
  }
  for (const int j : newly_done_) add_obstacle(positions[j]);
  tables_updated_ = true;
}

void PibtStepper::update_priorities(const int32_t* positions, const int32_t* goals,
                                    const uint8_t* done) {
  if (priorities_updated_) return;
  if (!tables_updated_) update_tables(positions, goals, done);
  pos_ = positions;
  ++step_;
  arrivals_.clear();
  for (int i = 0; i < n_; ++i) occ_now_[positions[i]] = i;  // goal_is_safe reads them
  // Progress records for HoldLimits::protected_stall, before the goal rule
  // reads them; only kept where that limit is set.
  choosing_protected_ = hold_limits_.protected_stall > 0;
  for (int k = 0; choosing_protected_ && k < static_cast<int>(order_.size()); ++k) {
    const int i = order_[k];
    const int32_t d = dist_[i][positions[i]];
    if (new_goal_[i] || retabled_[i] || d < closest_[i]) {
      closest_[i] = d;
      waiting_[i] = 0;
    } else {
      ++waiting_[i];
    }
    retabled_[i] = 0;
  }
  for (const int i : order_) {
    const int p = positions[i];
    if (new_goal_[i] || p == goal_[i]) {
      elapsed_[i] = 0;
      yielding_[i] = 0;
    } else if ((yielding_[i] || dist_[i][p] <= kYieldRadius) && !goal_is_safe(i)) {
      elapsed_[i] = 0;  // held back: yields like a robot resting on its goal
      yielding_[i] = 1;
      ++holds_;
    } else {
      yielding_[i] = 0;
      ++elapsed_[i];
    }
    held_for_[i] = yielding_[i] ? held_for_[i] + 1 : 0;
    const int32_t d = dist_[i][p];
    if (new_goal_[i] || d < best_[i]) {
      best_[i] = d;
      stall_[i] = 0;
    } else if (++stall_[i] % kStallSteps == 0) {
      tie_[i] = rng_.uniform();
      redrawn_[i] = 1;
    }
    priority_[i] = elapsed_[i] + tie_[i];
    float_priority_[i] = static_cast<float>(priority_[i]);
  }
  choosing_protected_ = false;
  for (const int i : order_) {
    const int k = protects_[i];
    held_[i] = yielding_[i] && !(hold_limits_.past_patience(held_for_[i]) &&
                                 hold_limits_.past_stall(k < 0 ? 0 : waiting_[k]) &&
                                 (!hold_limits_.only_in_the_way || stands_in_the_way(i, k)) &&
                                 (!hold_limits_.only_when_trapped || trapped(i)));
  }
  std::sort(order_.begin(), order_.end(), [this](int a, int b) {
    return priority_[a] != priority_[b] ? priority_[a] > priority_[b] : a < b;
  });
  for (int i = 0; i < n_; ++i) occ_now_[positions[i]] = -1;
  pos_ = nullptr;
  priorities_updated_ = true;
}

void PibtStepper::step(const int32_t* positions, const int32_t* goals, const uint8_t* done,
                       int32_t* next) {
  if (!priorities_updated_) update_priorities(positions, goals, done);
  tables_updated_ = false;
  priorities_updated_ = false;
  pos_ = positions;
  next_ = next;
  for (int i = 0; i < n_; ++i) {
    const int p = positions[i];
    occ_now_[p] = i;
    next[i] = -1;
    if (done[i]) {
      next[i] = p;
      occ_next_[p] = i;
    }
  }
  for (const int i : order_) {
    if (next[i] < 0) plan_robot(i, -1);
  }
  for (int i = 0; i < n_; ++i) {
    occ_now_[positions[i]] = -1;
    occ_next_[next[i]] = -1;
  }
  for (const int u : arrivals_) arriving_[u] = 0;
  pos_ = nullptr;
  next_ = nullptr;
}

}  // namespace gp
