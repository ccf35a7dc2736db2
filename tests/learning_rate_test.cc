// The learning-rate schedule (learner/learning_rate.h).

#include "learner/learning_rate.h"

#include <gtest/gtest.h>

namespace gp {
namespace {

TEST(LearningRate, ConstantIgnoresProgress) {
  PpoConfig c;
  c.learning_rate = 3e-4;
  c.env_step_budget = 1000;
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 0), 3e-4);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 5000), 3e-4);
}

TEST(LearningRate, LinearFallsToZeroAtTheBudgetAndStaysThere) {
  PpoConfig c;
  c.learning_rate = 1e-3;
  c.lr_schedule = LrSchedule::kLinear;
  c.env_step_budget = 1000;
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 0), 1e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 250), 0.75e-3);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 1000), 0.0);
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 1500), 0.0);  // a resumed run past its budget
}

TEST(LearningRate, LinearWithoutABudgetIsConstant) {
  PpoConfig c;
  c.learning_rate = 2e-4;
  c.lr_schedule = LrSchedule::kLinear;
  EXPECT_DOUBLE_EQ(scheduled_learning_rate(c, 123456), 2e-4);
}

}  // namespace
}  // namespace gp
