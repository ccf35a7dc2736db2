#include "model/intent_windows.h"

#include <algorithm>

#include "features/feature_batch.h"
#include "warehouse/grid_map.h"

namespace gp::model_detail {

void intent_windows(const float* p, const int64_t* robot_cell, const float* robot, int64_t scenes,
                    int64_t n, int64_t robot_features, int64_t h, int64_t w, int64_t r, float* out,
                    IntentScratch& scratch) {
  const int64_t side = 2 * r + 1, s = side * side, rf = robot_features;
  std::fill(out, out + scenes * n * 2 * s, 0.0f);
  // Per scene, the moves by the cell they end on: a list through `next` from
  // `first[cell]`, entry e = robot * 5 + action.
  auto& first = scratch.first;
  auto& next = scratch.next;
  auto& touched = scratch.touched;
  first.assign(static_cast<size_t>(h * w), -1);
  next.assign(static_cast<size_t>(n * kNumActions), -1);
  for (int64_t b = 0; b < scenes; ++b) {
    const int64_t* cell = robot_cell + b * n;
    const float* q = p + b * n * kNumActions;
    const float* f = robot + b * n * rf;
    const auto outranks = [&](int64_t j, int64_t i) {
      const float ej = f[j * rf + kRobotElapsed], ei = f[i * rf + kRobotElapsed];
      if (ej != ei) return ej > ei;
      const float tj = f[j * rf + kRobotTie], ti = f[i * rf + kRobotTie];
      return tj != ti ? tj > ti : j < i;
    };
    touched.clear();
    for (int64_t j = 0; j < n; ++j) {
      const int64_t y = cell[j] / w, x = cell[j] % w;
      for (int a = 0; a < kNumActions; ++a) {
        const int64_t yy = y + kActionDy[a], xx = x + kActionDx[a];
        if (q[j * kNumActions + a] <= 0.0f || yy < 0 || yy >= h || xx < 0 || xx >= w) continue;
        const int64_t c = yy * w + xx, e = j * kNumActions + a;
        if (first[c] < 0) touched.push_back(c);
        next[e] = first[c];
        first[c] = static_cast<int32_t>(e);
      }
    }
    for (int64_t i = 0; i < n; ++i) {
      const int64_t y = cell[i] / w, x = cell[i] % w;
      float* row = out + (b * n + i) * 2 * s;
      for (int64_t dy = -r, k = 0; dy <= r; ++dy) {
        for (int64_t dx = -r; dx <= r; ++dx, ++k) {
          const int64_t yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= h || xx < 0 || xx >= w) continue;
          for (int32_t e = first[yy * w + xx]; e >= 0; e = next[e]) {
            const int64_t j = e / kNumActions;
            if (j != i) row[(outranks(j, i) ? 0 : s) + k] += q[e];
          }
        }
      }
    }
    for (const int64_t c : touched) first[c] = -1;
  }
}

}  // namespace gp::model_detail
