#pragma once
// The random-walk baseline: each robot picks uniformly among its legal actions
// (wait included); a robot on its goal stays.

#include <cstdint>

#include "sim/warehouse_sim.h"
#include "util/rng.h"

namespace gp {

// Writes one action per robot of `sim`.
void random_walk_actions(const WarehouseSim& sim, Rng& rng, uint8_t* actions);

}  // namespace gp
