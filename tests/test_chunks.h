#pragma once
// A well-formed trajectory chunk on a small open map, for the learner's
// torch-free tests: robots walk east one cell per step, nobody is done.

#include <cstdint>
#include <memory>
#include <string>

#include "test_maps.h"
#include "wire.pb.h"

namespace gp::test {

// The model fingerprint the test chunks carry.
inline constexpr uint64_t kTestModelHash = 0x7e57;

// 6x3 open map; node id = y * 6 + x (no obstacles).
inline std::shared_ptr<const GridMap> open_6x3() {
  return map_from_rows({"......", "......", "......"});
}

// T steps of N robots (N <= 3): robot i starts at (0, i), goal (5, i), moves east.
inline graphprox::proto::TrajectoryChunk east_walk_chunk(const GridMap& map, int steps,
                                                         int robots) {
  graphprox::proto::TrajectoryChunk c;
  c.set_map_hash(map.fingerprint());
  c.set_model_hash(kTestModelHash);
  c.set_num_robots(static_cast<uint32_t>(robots));
  c.set_steps(static_cast<uint32_t>(steps));
  c.set_policy_version(3);
  for (int t = 0; t <= steps; ++t) {
    for (int i = 0; i < robots; ++i) {
      c.add_positions(i * 6 + t);
      c.add_goals(i * 6 + 5);
      c.mutable_done()->push_back('\0');
    }
  }
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < robots; ++i) {
      c.mutable_actions()->push_back(static_cast<char>(kEast));
      c.add_log_probs(-0.5f);
      c.add_values(0.25f);
      c.add_rewards(-0.05f);
    }
  }
  return c;
}

}  // namespace gp::test
