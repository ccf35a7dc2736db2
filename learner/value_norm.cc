#include "learner/value_norm.h"

#include <algorithm>
#include <cmath>

namespace gp {

ValueNorm::ValueNorm(double beta, double epsilon) : beta_(beta), epsilon_(epsilon) {}

void ValueNorm::update(const float* values, const unsigned char* mask, size_t count) {
  double sum = 0.0, sum_sq = 0.0;
  size_t used = 0;
  for (size_t k = 0; k < count; ++k) {
    if (mask && !mask[k]) continue;
    sum += values[k];
    sum_sq += static_cast<double>(values[k]) * values[k];
    ++used;
  }
  if (used == 0) return;
  const double w = beta_;
  running_mean = w * running_mean + (1.0 - w) * sum / used;
  running_mean_sq = w * running_mean_sq + (1.0 - w) * sum_sq / used;
  debias = w * debias + (1.0 - w);
}

double ValueNorm::mean() const {
  return debias > 0.0 ? running_mean / std::max(debias, epsilon_) : 0.0;
}

double ValueNorm::stddev() const {
  if (debias <= 0.0) return 1.0;
  const double m = mean();
  const double var = running_mean_sq / std::max(debias, epsilon_) - m * m;
  return std::sqrt(std::max(var, 1e-2));
}

}  // namespace gp
