// What a robot reads in a round of intent exchange (GraphProxNet's
// intent_rounds): where the robots around it mean to go next. Plain C++ on
// the tensors' buffers, so this file stays free of the LibTorch headers.
// Internal to common/model.
#pragma once

#include <cstdint>
#include <vector>

namespace gp::model_detail {

// A robot outranks another by PIBT's order of their priority features
// (robot[j, kRobotElapsed], then kRobotTie), ties going to the lower index.
// `f` is one scene's robot features [N, rf].
bool outranks(const float* f, int64_t rf, int64_t j, int64_t i);

// For every robot i of every scene and every cell of its (2r+1)^2 window
// (row-major, the actor's window order), the expected number of other robots
// that end the next step on that cell when each robot j draws its move from
// p[b, j] (wait, N, E, S, W): out[b, i, 0..S) counts the robots that outrank
// i, out[b, i, S..2S) the others. Moves off the grid count nowhere; illegal
// moves carry probability 0 anyway.
//   p      float [B, N, 5]      robot_cell int64 [B, N] (y * w + x, inside the grid)
//   robot  float [B, N, R]      R > kRobotTie
//   out    float [B, N, 2S]     written whole
// With `committed` ([B, N] moves, 0..4 or -1 for not yet chosen), a robot
// that outranks i counts 1 on the cell its committed move ends on instead of
// its expectation; every robot that outranks i and could end the step in
// i's window (Chebyshev distance at most r + 1) must have a move then.
// With `rows` (indices b * N + i, `count` of them), only those robots' rows
// are written, out being [count, 2S] in that order.
struct IntentScratch {
  std::vector<int32_t> first, next;
  std::vector<int64_t> touched;
  std::vector<int64_t> row_scene;
};
struct IntentRows {
  const int64_t* committed = nullptr;
  const int64_t* rows = nullptr;
  int64_t count = 0;
};
void intent_windows(const float* p, const int64_t* robot_cell, const float* robot, int64_t scenes,
                    int64_t n, int64_t robot_features, int64_t h, int64_t w, int64_t r, float* out,
                    IntentScratch& scratch, const IntentRows& select = {});

// Reservations under ranked decoding: for every robot of `rows` (indices
// b * N + i, `count` of them), reserved[k * 5 + a] = 1 when its move a ends
// on the cell a robot that outranks it has committed to end on, or swaps
// with such a robot (takes the cell it leaves towards i's cell), else 0.
// Every robot that outranks i within Chebyshev distance 2 must have a
// committed move ([B, N], 0..4, -1 for none yet); a move off the grid is
// never reserved (the action mask forbids it).
void reserved_moves(const int64_t* robot_cell, const float* robot, const int64_t* committed,
                    int64_t scenes, int64_t n, int64_t robot_features, int64_t h, int64_t w,
                    const int64_t* rows, int64_t count, uint8_t* reserved, IntentScratch& scratch);

// The order of ranked decoding: robot i's wave is 0 when no robot that
// outranks it stands within Chebyshev distance `reach` of it, else one more
// than the largest wave among those that do. Robots of one wave can choose
// together once every earlier wave has chosen. Returns the number of waves;
// wave[b * N + i] is written for every robot.
int64_t rank_waves(const int64_t* robot_cell, const float* robot, int64_t scenes, int64_t n,
                   int64_t robot_features, int64_t h, int64_t w, int64_t reach, int32_t* wave,
                   IntentScratch& scratch);

}  // namespace gp::model_detail
