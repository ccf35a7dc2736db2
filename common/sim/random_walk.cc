#include "sim/random_walk.h"

namespace gp {

void random_walk_actions(const WarehouseSim& sim, Rng& rng, uint8_t* actions) {
  const int32_t* next = sim.map().next_table();
  const int32_t* pos = sim.positions();
  const uint8_t* done = sim.done();
  for (int i = 0, n = sim.num_robots(); i < n; ++i) {
    if (done[i]) {
      actions[i] = kWait;
      continue;
    }
    const int32_t* row = next + pos[i] * kNumActions;
    uint8_t legal[kNumActions];
    uint32_t count = 0;
    for (int a = 0; a < kNumActions; ++a) {
      if (row[a] >= 0) legal[count++] = static_cast<uint8_t>(a);
    }
    actions[i] = legal[rng.below(count)];
  }
}

}  // namespace gp
