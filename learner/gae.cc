#include "learner/gae.h"

#include <cstddef>

namespace gp {

void compute_gae(const GaeInputs& in, float gamma, float lambda, float* advantages,
                 float* returns) {
  for (int j = in.transitions - 1; j >= 0; --j) {
    const bool chained = !in.breaks[j] && j + 1 < in.transitions;
    const size_t begin = in.robot_begin ? static_cast<size_t>(in.robot_begin[j])
                                        : static_cast<size_t>(j) * static_cast<size_t>(in.robots);
    const size_t n = in.robot_begin ? static_cast<size_t>(in.robot_begin[j + 1]) - begin
                                    : static_cast<size_t>(in.robots);
    // A chained transition is the next step of the same chunk: the same robots.
    for (size_t i = 0; i < n; ++i) {
      const size_t k = begin + i;
      if (!in.active[k]) {
        advantages[k] = 0.0f;
        returns[k] = in.values[k];
        continue;
      }
      const float live = in.terminal[k] ? 0.0f : 1.0f;
      const float delta = in.rewards[k] + gamma * live * in.next_values[k] - in.values[k];
      const float carried = chained ? advantages[k + n] : 0.0f;
      advantages[k] = delta + gamma * lambda * live * carried;
      returns[k] = advantages[k] + in.values[k];
    }
  }
}

}  // namespace gp
