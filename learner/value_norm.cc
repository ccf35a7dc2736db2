#include "learner/value_norm.h"

#include <algorithm>
#include <cmath>

namespace gp {

ValueNorm::ValueNorm(double beta, double epsilon) : beta_(beta), epsilon_(epsilon) {}

std::array<double, 3> ValueNorm::sums(const float* values, const unsigned char* mask,
                                      size_t count) {
  std::array<double, 3> s = {0.0, 0.0, 0.0};
  for (size_t k = 0; k < count; ++k) {
    if (mask && !mask[k]) continue;
    s[0] += values[k];
    s[1] += static_cast<double>(values[k]) * values[k];
    s[2] += 1.0;
  }
  return s;
}

void ValueNorm::update(const float* values, const unsigned char* mask, size_t count) {
  const std::array<double, 3> s = sums(values, mask, count);
  update_from_sums(s[0], s[1], s[2]);
}

void ValueNorm::update_from_sums(double sum, double sum_sq, double count) {
  if (count <= 0.0) return;
  const double w = beta_;
  running_mean = w * running_mean + (1.0 - w) * sum / count;
  running_mean_sq = w * running_mean_sq + (1.0 - w) * sum_sq / count;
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
