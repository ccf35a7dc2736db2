#pragma once
// Value normalisation as in MAPPO's ValueNorm (Yu et al. 2022,
// onpolicy/utils/valuenorm.py): the critic learns returns standardised by a
// debiased exponential running mean and variance, and its outputs are
// de-normalised for GAE. Chosen over PopArt because PopArt rewrites the value
// head's weights whenever the statistics move, which needs to know the
// model's last layer; ValueNorm only needs the critic's output, so it works
// for every ActorCritic (GNN or CNN).

#include <array>
#include <cstddef>

namespace gp {

class ValueNorm {
 public:
  // beta: weight of the old statistics per update (MAPPO: 0.99999).
  explicit ValueNorm(double beta = 0.99999, double epsilon = 1e-5);

  // Folds in the mean and variance of `values[k]` where mask[k] (all when
  // mask is null).
  void update(const float* values, const unsigned char* mask, size_t count);
  // The same from the values' sum, sum of squares and count (summed over
  // learner ranks); a count of 0 changes nothing.
  void update_from_sums(double sum, double sum_sq, double count);
  // {sum, sum of squares, count} of values[k] where mask[k].
  static std::array<double, 3> sums(const float* values, const unsigned char* mask, size_t count);

  double mean() const;
  double stddev() const;
  float normalise(float v) const { return static_cast<float>((v - mean()) / stddev()); }
  float denormalise(float v) const { return static_cast<float>(v * stddev() + mean()); }
  bool initialised() const { return debias > 0.0; }

  // The raw state, for checkpoints.
  double running_mean = 0.0, running_mean_sq = 0.0, debias = 0.0;

 private:
  double beta_, epsilon_;
};

}  // namespace gp
