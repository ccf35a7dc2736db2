#pragma once
// Where a piece of LibTorch code spends its time, by operator: runs it under
// LibTorch's (legacy, CPU) profiler and sums each operator's self time - its
// time minus that of the operators it called. Autograd's backward nodes
// appear under their own names ("AddmmBackward0", "SelfAndMean", ...), so a
// training step splits into its forward and backward pieces.

#include <functional>
#include <string>
#include <vector>

namespace gp::bench {

struct OpTime {
  std::string name;
  double self_ms = 0;  // per call of the profiled code
  double calls = 0;    // per call of the profiled code
};

struct OpProfile {
  double wall_ms = 0;       // per call of the profiled code, under the profiler
  std::vector<OpTime> ops;  // largest self time first
};

// Runs `fn` `calls` times under the profiler (after one call without it).
OpProfile profile_ops(const std::function<void()>& fn, int calls);

// Prints the top `rows` operators with their share of the wall time, and
// what remains outside any operator (the code's own C++: featurising,
// custom kernels' bookkeeping).
void print_op_profile(const OpProfile& profile, int rows);

}  // namespace gp::bench
