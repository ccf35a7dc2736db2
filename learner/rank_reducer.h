#pragma once
// The collective operations a data-parallel PPO update needs from its
// learner ranks (learner/learner_ranks.h implements them on c10d's
// ProcessGroupGloo). Every rank must make the same calls in the same order;
// each call returns once every rank has made it. A lost rank makes them
// throw std::runtime_error.

#include <torch/torch.h>

#include <cstddef>
#include <vector>

namespace gp {

class RankReducer {
 public:
  virtual ~RankReducer() = default;
  virtual int rank() const = 0;
  virtual int world_size() const = 0;
  // Element-wise over the ranks, in place.
  virtual void sum(double* values, size_t count) = 0;
  virtual void max(double* values, size_t count) = 0;
  // Sums every parameter's gradient over the ranks, in place, as one flat
  // buffer; an undefined gradient counts as zeros (a rank without data).
  virtual void sum_gradients(const std::vector<torch::Tensor>& parameters) = 0;
  // Seconds spent inside the calls above since the last take.
  virtual double take_seconds() = 0;
};

}  // namespace gp
