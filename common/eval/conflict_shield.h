#pragma once
// A conflict shield for decentralised policies: before the joint action goes
// to the simulator, the moves that would take part in a vertex or swap
// conflict (the ones WarehouseSim counts as collisions) become waits.
//
// Among robots that intend to end the step on one node, a robot that stays
// there (waits, is done, or was made to wait) keeps it; otherwise the mover
// with the highest priority does. Of two robots that would swap, the one
// with the lower priority waits. A robot made to wait claims its own node,
// which can displace a mover heading there, so the rules repeat until no
// conflict is left. What remains are chains and rotations, which the
// simulator executes (or holds by its cascade rule) without a collision.
//
// Priority: farther from its goal first (BFS distance, as PIBT's base
// priority), ties by the lower robot index. Allocates only when the map or
// the robot count changes.

#include <cstdint>
#include <memory>
#include <vector>

#include "planners/distance_table.h"
#include "sim/warehouse_sim.h"

namespace gp {

class ConflictShield {
 public:
  // Rewrites `actions` (one per robot) in place; returns how many moves it
  // turned into waits.
  int apply(const WarehouseSim& sim, uint8_t* actions);

 private:
  bool outranks(int a, int b) const;

  const GridMap* map_ = nullptr;
  std::unique_ptr<DistanceCache> distances_;
  std::vector<int32_t> target_, priority_, claimant_, touched_;
  std::vector<uint8_t> stays_;
};

}  // namespace gp
