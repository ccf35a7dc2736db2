#include "learner/gae.h"

#include <cstddef>

namespace gp {

void compute_gae(const GaeInputs& in, float gamma, float lambda, float* advantages,
                 float* returns) {
  const size_t n = static_cast<size_t>(in.robots);
  for (int j = in.transitions - 1; j >= 0; --j) {
    const bool chained = !in.breaks[j] && j + 1 < in.transitions;
    for (size_t i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(j) * n + i;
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
