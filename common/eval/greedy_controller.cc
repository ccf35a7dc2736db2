#include "eval/greedy_controller.h"

#include <stdexcept>
#include <string>

namespace gp {

GreedyController::GreedyController(double epsilon) : epsilon_(epsilon) {
  if (!(epsilon >= 0.0 && epsilon <= 1.0))
    throw std::invalid_argument("GreedyController: epsilon must be in [0, 1], got " +
                                std::to_string(epsilon));
}

void GreedyController::begin_episode(const WarehouseSim& sim, uint64_t seed) {
  rng_.reseed(seed);
  if (!cache_ || &cache_->map() != &sim.map())
    cache_ = std::make_unique<DistanceCache>(sim.map_ptr());
  const int32_t* goals = sim.goals();
  for (int i = 0; i < sim.num_robots(); ++i) cache_->to(goals[i]);  // warm up outside act()
}

void GreedyController::act(const WarehouseSim& sim, uint8_t* actions) {
  if (!cache_) throw std::logic_error("GreedyController::act before begin_episode");
  const int32_t* next = sim.map().next_table();
  const int32_t* pos = sim.positions();
  const int32_t* goals = sim.goals();
  const uint8_t* done = sim.done();
  for (int i = 0, n = sim.num_robots(); i < n; ++i) {
    if (done[i]) {
      actions[i] = kWait;
      continue;
    }
    const int32_t* row = next + pos[i] * kNumActions;
    uint8_t options[kNumActions];
    uint32_t count = 0;
    if (epsilon_ > 0.0 && rng_.uniform() < epsilon_) {
      count = static_cast<uint32_t>(sim.map().legal_actions(pos[i], options));
    } else {
      const std::vector<int32_t>& d = cache_->to(goals[i]);  // new goals (lifelong) allocate
      for (int a = 1; a < kNumActions; ++a) {
        const int u = row[a];
        if (u >= 0 && d[u] < d[pos[i]] && sim.robot_at(u) < 0)
          options[count++] = static_cast<uint8_t>(a);
      }
    }
    actions[i] = count ? options[count > 1 ? rng_.below(count) : 0] : uint8_t{kWait};
  }
}

}  // namespace gp
