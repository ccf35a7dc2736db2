#include "eval/random_controller.h"

#include "sim/random_walk.h"

namespace gp {

void RandomController::begin_episode(const WarehouseSim& /*sim*/, uint64_t seed) {
  rng_.reseed(seed);
}

void RandomController::act(const WarehouseSim& sim, uint8_t* actions) {
  random_walk_actions(sim, rng_, actions);
}

}  // namespace gp
