#include "sim/random_walk.h"

namespace gp {

void random_walk_actions(const WarehouseSim& sim, Rng& rng, uint8_t* actions) {
  const GridMap& map = sim.map();
  const int32_t* pos = sim.positions();
  const uint8_t* done = sim.done();
  for (int i = 0, n = sim.num_robots(); i < n; ++i) {
    if (done[i]) {
      actions[i] = kWait;
      continue;
    }
    uint8_t legal[kNumActions];
    const uint32_t count = static_cast<uint32_t>(map.legal_actions(pos[i], legal));
    actions[i] = legal[rng.below(count)];
  }
}

}  // namespace gp
