#include "eval/conflict_shield.h"

namespace gp {

bool ConflictShield::outranks(int a, int b) const {
  return priority_[a] != priority_[b] ? priority_[a] > priority_[b] : a < b;
}

int ConflictShield::apply(const WarehouseSim& sim, uint8_t* actions) {
  const GridMap& map = sim.map();
  const int n = sim.num_robots();
  if (map_ != &map) {
    map_ = &map;
    distances_ = std::make_unique<DistanceCache>(sim.map_ptr());
    claimant_.assign(map.num_nodes(), -1);
  }
  target_.resize(n);
  priority_.resize(n);
  stays_.resize(n);
  const int32_t* pos = sim.positions();
  const int32_t* goal = sim.goals();
  const uint8_t* done = sim.done();
  for (int i = 0; i < n; ++i) {
    const int t =
        done[i] ? -1 : map.next(pos[i], actions[i] < kNumActions ? int{actions[i]} : int{kWait});
    target_[i] = t < 0 ? pos[i] : t;
    stays_[i] = target_[i] == pos[i];
    priority_[i] = distances_->distance(pos[i], goal[i]);
  }
  int changed = 0;
  for (bool again = true; again;) {
    again = false;
    // Who keeps each node: a robot that stays, else the best mover.
    touched_.clear();
    for (int i = 0; i < n; ++i) {
      int& c = claimant_[target_[i]];
      if (c < 0) {
        c = i;
        touched_.push_back(target_[i]);
      } else if (!stays_[c] && (stays_[i] || outranks(i, c))) {
        c = i;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (stays_[i]) continue;
      bool wait = claimant_[target_[i]] != i;
      if (!wait) {
        const int j = sim.robot_at(target_[i]);  // a swap partner moves into i's node
        wait = j >= 0 && !stays_[j] && target_[j] == pos[i] && outranks(j, i);
      }
      if (wait) {
        stays_[i] = 1;
        target_[i] = pos[i];
        actions[i] = kWait;
        ++changed;
        again = true;
      }
    }
    for (int v : touched_) claimant_[v] = -1;
  }
  return changed;
}

}  // namespace gp
