// ValueNorm: debiased running statistics (the first update gives the batch's
// own mean and std exactly), masking, round trips, the variance floor.

#include "learner/value_norm.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace gp {
namespace {

TEST(ValueNorm, FirstUpdateStandardisesTheBatch) {
  ValueNorm vn;
  EXPECT_FALSE(vn.initialised());
  EXPECT_EQ(vn.normalise(3.0f), 3.0f);
  const std::vector<float> v = {1, 3, 5, 7, 100};
  const std::vector<unsigned char> mask = {1, 1, 1, 1, 0};
  vn.update(v.data(), mask.data(), v.size());
  EXPECT_TRUE(vn.initialised());
  EXPECT_NEAR(vn.mean(), 4.0, 1e-6);
  EXPECT_NEAR(vn.stddev(), std::sqrt(5.0), 1e-5);
  EXPECT_NEAR(vn.normalise(4.0f), 0.0f, 1e-5);
  EXPECT_NEAR(vn.denormalise(vn.normalise(6.5f)), 6.5f, 1e-5);
}

TEST(ValueNorm, LaterUpdatesAverageAndTheVarianceHasAFloor) {
  ValueNorm vn(0.5);
  const std::vector<float> a = {2, 2}, b = {4, 4};
  vn.update(a.data(), nullptr, a.size());
  vn.update(b.data(), nullptr, b.size());
  // debias = 0.75, mean = (0.5 * 0.5 * 2 + 0.5 * 4) / 0.75 = 10 / 3
  EXPECT_NEAR(vn.mean(), 10.0 / 3.0, 1e-9);
  ValueNorm flat;
  flat.update(a.data(), nullptr, a.size());
  EXPECT_NEAR(flat.stddev(), 0.1, 1e-9);  // sqrt of the 1e-2 floor
}

}  // namespace
}  // namespace gp
