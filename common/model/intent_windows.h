// What a robot reads in a round of intent exchange (GraphProxNet's
// intent_rounds): where the robots around it mean to go next. Plain C++ on
// the tensors' buffers, so this file stays free of the LibTorch headers.
// Internal to common/model.
#pragma once

#include <cstdint>
#include <vector>

namespace gp::model_detail {

// For every robot i of every scene and every cell of its (2r+1)^2 window
// (row-major, the actor's window order), the expected number of other robots
// that end the next step on that cell when each robot j draws its move from
// p[b, j] (wait, N, E, S, W): out[b, i, 0..S) counts the robots that outrank
// i, out[b, i, S..2S) the others. A robot outranks another by PIBT's order of
// their priority features (robot[b, j, kRobotElapsed], then kRobotTie), ties
// going to the lower index. Moves off the grid count nowhere; illegal moves
// carry probability 0 anyway.
//   p      float [B, N, 5]      robot_cell int64 [B, N] (y * w + x, inside the grid)
//   robot  float [B, N, R]      R > kRobotTie
//   out    float [B, N, 2S]     written whole
struct IntentScratch {
  std::vector<int32_t> first, next;
  std::vector<int64_t> touched;
};
void intent_windows(const float* p, const int64_t* robot_cell, const float* robot, int64_t scenes,
                    int64_t n, int64_t robot_features, int64_t h, int64_t w, int64_t r, float* out,
                    IntentScratch& scratch);

}  // namespace gp::model_detail
