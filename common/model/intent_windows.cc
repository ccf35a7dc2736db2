#include "model/intent_windows.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "features/feature_batch.h"
#include "warehouse/grid_map.h"

namespace gp::model_detail {

bool outranks(const float* f, int64_t rf, int64_t j, int64_t i) {
  const float ej = f[j * rf + kRobotElapsed], ei = f[i * rf + kRobotElapsed];
  if (ej != ei) return ej > ei;
  const float tj = f[j * rf + kRobotTie], ti = f[i * rf + kRobotTie];
  return tj != ti ? tj > ti : j < i;
}

namespace {

// The cell robot j's move a ends on, or -1 off the grid.
int64_t end_cell(int64_t cell, int a, int64_t h, int64_t w) {
  const int64_t y = cell / w + kActionDy[a], x = cell % w + kActionDx[a];
  return y < 0 || y >= h || x < 0 || x >= w ? -1 : y * w + x;
}

}  // namespace

void intent_windows(const float* p, const int64_t* robot_cell, const float* robot, int64_t scenes,
                    int64_t n, int64_t robot_features, int64_t h, int64_t w, int64_t r, float* out,
                    IntentScratch& scratch, const IntentRows& select) {
  const int64_t side = 2 * r + 1, s = side * side, rf = robot_features;
  const int64_t rows_out = select.rows ? select.count : scenes * n;
  std::fill(out, out + rows_out * 2 * s, 0.0f);
  // Per scene, the moves by the cell they end on: a list through `next` from
  // `first[cell]`, entry e = robot * 5 + action; with committed moves, the
  // robots by the cell their move ends on, through `next[n * 5 + robot]`
  // from `first[h * w + cell]`.
  auto& first = scratch.first;
  auto& next = scratch.next;
  auto& touched = scratch.touched;
  const int64_t cells = h * w;
  first.assign(static_cast<size_t>(2 * cells), -1);
  next.assign(static_cast<size_t>(n * kNumActions + n), -1);
  int64_t k_row = 0;  // the next of select.rows to write
  for (int64_t b = 0; b < scenes; ++b) {
    int64_t row_begin = 0, row_end = n;  // this scene's robots to write
    if (select.rows) {
      const int64_t k0 = k_row;
      while (k_row < select.count && select.rows[k_row] / n == b) ++k_row;
      if (k_row == k0) continue;
      row_begin = k0;
      row_end = k_row;
    }
    const int64_t* cell = robot_cell + b * n;
    const float* q = p + b * n * kNumActions;
    const float* f = robot + b * n * rf;
    const int64_t* committed = select.committed ? select.committed + b * n : nullptr;
    touched.clear();
    for (int64_t j = 0; j < n; ++j) {
      for (int a = 0; a < kNumActions; ++a) {
        const int64_t c = end_cell(cell[j], a, h, w);
        if (q[j * kNumActions + a] <= 0.0f || c < 0) continue;
        const int64_t e = j * kNumActions + a;
        if (first[c] < 0) touched.push_back(c);
        next[e] = first[c];
        first[c] = static_cast<int32_t>(e);
      }
      if (committed && committed[j] >= 0) {
        if (committed[j] >= kNumActions)
          throw std::invalid_argument("committed move " + std::to_string(committed[j]) +
                                      " of robot " + std::to_string(j) + " is not 0..4");
        const int64_t c = end_cell(cell[j], static_cast<int>(committed[j]), h, w);
        if (c < 0) continue;
        if (first[cells + c] < 0) touched.push_back(cells + c);
        next[n * kNumActions + j] = first[cells + c];
        first[cells + c] = static_cast<int32_t>(j);
      }
    }
    for (int64_t k = row_begin; k < row_end; ++k) {
      const int64_t i = select.rows ? select.rows[k] % n : k;
      const int64_t y = cell[i] / w, x = cell[i] % w;
      float* row = out + (select.rows ? k : b * n + i) * 2 * s;
      for (int64_t dy = -r, at = 0; dy <= r; ++dy) {
        for (int64_t dx = -r; dx <= r; ++dx, ++at) {
          const int64_t yy = y + dy, xx = x + dx;
          if (yy < 0 || yy >= h || xx < 0 || xx >= w) continue;
          const int64_t c = yy * w + xx;
          for (int32_t e = first[c]; e >= 0; e = next[e]) {
            const int64_t j = e / kNumActions;
            if (j == i) continue;
            if (!outranks(f, rf, j, i)) {
              row[s + at] += q[e];
            } else if (!committed) {
              row[at] += q[e];
            } else if (committed[j] < 0) {
              throw std::logic_error("robot " + std::to_string(j) + " outranks robot " +
                                     std::to_string(i) + " but has no committed move");
            }
          }
          if (!committed) continue;
          for (int32_t j = first[cells + c]; j >= 0; j = next[n * kNumActions + j])
            if (j != i && outranks(f, rf, j, i)) row[at] += 1.0f;
        }
      }
    }
    for (const int64_t c : touched) first[c] = -1;
  }
}

void reserved_moves(const int64_t* robot_cell, const float* robot, const int64_t* committed,
                    int64_t scenes, int64_t n, int64_t robot_features, int64_t h, int64_t w,
                    const int64_t* rows, int64_t count, uint8_t* reserved, IntentScratch& scratch) {
  const int64_t rf = robot_features;
  auto& occupant = scratch.first;  // robot on each cell of the current scene, -1
  occupant.assign(static_cast<size_t>(h * w), -1);
  std::fill(reserved, reserved + count * kNumActions, uint8_t{0});
  for (int64_t k = 0; k < count; ++k)
    if (rows[k] < 0 || rows[k] >= scenes * n)
      throw std::invalid_argument("row " + std::to_string(rows[k]) + " is not a robot of " +
                                  std::to_string(scenes) + " scenes of " + std::to_string(n));
  for (int64_t k0 = 0; k0 < count;) {
    const int64_t b = rows[k0] / n;
    int64_t k1 = k0;
    while (k1 < count && rows[k1] / n == b) ++k1;
    const int64_t* cell = robot_cell + b * n;
    const float* f = robot + b * n * rf;
    const int64_t* moves = committed + b * n;
    for (int64_t j = 0; j < n; ++j)
      occupant[static_cast<size_t>(cell[j])] = static_cast<int32_t>(j);
    for (int64_t k = k0; k < k1; ++k) {
      const int64_t i = rows[k] % n;
      const int64_t y = cell[i] / w, x = cell[i] % w;
      uint8_t* out = reserved + k * kNumActions;
      for (int64_t yy = std::max<int64_t>(0, y - 2); yy <= std::min(h - 1, y + 2); ++yy)
        for (int64_t xx = std::max<int64_t>(0, x - 2); xx <= std::min(w - 1, x + 2); ++xx) {
          const int32_t j = occupant[static_cast<size_t>(yy * w + xx)];
          if (j < 0 || j == i || !outranks(f, rf, j, i)) continue;
          if (moves[j] < 0 || moves[j] >= kNumActions)
            throw std::logic_error("robot " + std::to_string(j) + " outranks robot " +
                                   std::to_string(i) + " but has no committed move");
          const int64_t taken = end_cell(cell[j], static_cast<int>(moves[j]), h, w);
          for (int a = 0; a < kNumActions; ++a) {
            const int64_t c = end_cell(cell[i], a, h, w);
            if (c < 0) continue;
            if (c == taken || (a != 0 && c == cell[j] && taken == cell[i])) out[a] = 1;
          }
        }
    }
    for (int64_t j = 0; j < n; ++j) occupant[static_cast<size_t>(cell[j])] = -1;
    k0 = k1;
  }
}

int64_t rank_waves(const int64_t* robot_cell, const float* robot, int64_t scenes, int64_t n,
                   int64_t robot_features, int64_t h, int64_t w, int64_t reach, int32_t* wave,
                   IntentScratch& scratch) {
  const int64_t rf = robot_features;
  auto& occupant = scratch.first;  // robot on each cell of the scene, -1
  auto& order = scratch.touched;
  occupant.assign(static_cast<size_t>(h * w), -1);
  int64_t waves = 0;
  for (int64_t b = 0; b < scenes; ++b) {
    const int64_t* cell = robot_cell + b * n;
    const float* f = robot + b * n * rf;
    int32_t* out = wave + b * n;
    order.resize(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
    std::sort(order.begin(), order.end(),
              [&](int64_t j, int64_t i) { return outranks(f, rf, j, i); });
    // In rank order: the robots already on `occupant` are those that
    // outrank the one placed next.
    for (const int64_t i : order) {
      const int64_t y = cell[i] / w, x = cell[i] % w;
      int32_t mine = 0;
      for (int64_t yy = std::max<int64_t>(0, y - reach); yy <= std::min(h - 1, y + reach); ++yy)
        for (int64_t xx = std::max<int64_t>(0, x - reach); xx <= std::min(w - 1, x + reach); ++xx) {
          const int32_t j = occupant[static_cast<size_t>(yy * w + xx)];
          if (j >= 0) mine = std::max(mine, out[j] + 1);
        }
      out[i] = mine;
      occupant[static_cast<size_t>(cell[i])] = static_cast<int32_t>(i);
      waves = std::max<int64_t>(waves, mine + 1);
    }
    for (int64_t i = 0; i < n; ++i) occupant[static_cast<size_t>(cell[i])] = -1;
  }
  return waves;
}

}  // namespace gp::model_detail
