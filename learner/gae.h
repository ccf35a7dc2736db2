#pragma once
// Generalised advantage estimation (Schulman et al. 2016) per robot over a
// sequence of transitions j = 0..J-1 of N robots each, row-major [j * N + i]:
//
//   delta_j = r_j + gamma * (1 - terminal_j) * V(next_j) - V(s_j)
//   A_j     = delta_j + gamma * lambda * (1 - terminal_j) * (1 - break_j) * A_{j+1}
//   R_j     = A_j + V(s_j)                                      (value target)
//
// terminal (per robot): the robot has no future reward after transition j -
// it arrived (it is done in the next state) or its episode ended on its own
// (every robot done). A time-limit end is not terminal: next_values then
// holds V(final state) and bootstraps the cut-off return.
// break (per transition): transition j + 1 does not follow j (an episode or a
// chunk ended at j), so the recursion restarts there.
// Robots that are not active (already done before j) get A = 0 and R = V.

#include <cstdint>

namespace gp {

struct GaeInputs {
  int transitions = 0;                 // J
  int robots = 0;                      // N
  const float* rewards = nullptr;      // [J * N]
  const float* values = nullptr;       // [J * N] V(s_j)
  const float* next_values = nullptr;  // [J * N] V(next state of j)
  const uint8_t* active = nullptr;     // [J * N] 1 = robot not yet done at j
  const uint8_t* terminal = nullptr;   // [J * N]
  const uint8_t* breaks = nullptr;     // [J]
  // Ragged batches (robot counts differ between chunks): transition j owns
  // entries [robot_begin[j], robot_begin[j + 1]); `robots` is then unused.
  // Null: every transition has `robots` robots, entry j * N + i.
  const int64_t* robot_begin = nullptr;  // [J + 1]
};

// Writes advantages and returns, one per robot entry.
void compute_gae(const GaeInputs& in, float gamma, float lambda, float* advantages, float* returns);

}  // namespace gp
