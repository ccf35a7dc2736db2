// Why a learner's run ends (learner/run_end.h): the first reason that holds,
// in order: displaced, signal, env-step budget, target success, wall time.

#include "learner/run_end.h"

#include <gtest/gtest.h>

namespace gp {
namespace {

TEST(RunEnd, NoLimitNoEnd) { EXPECT_FALSE(end_reason({}, {})); }

TEST(RunEnd, BudgetReached) {
  RunProgress p;
  p.env_steps = 100;
  EXPECT_EQ(end_reason({100, 0.0, 20, 0.0}, p), "env-step budget reached");
  p.env_steps = 99;
  EXPECT_FALSE(end_reason({100, 0.0, 20, 0.0}, p));
}

TEST(RunEnd, TargetSuccessCountsOnlyWithEnoughEpisodes) {
  RunProgress p;
  p.success_rate = 95.0;
  p.window_episodes = 19;
  EXPECT_FALSE(end_reason({0, 90.0, 20, 0.0}, p));
  p.window_episodes = 20;
  EXPECT_EQ(end_reason({0, 90.0, 20, 0.0}, p), "target success reached");
}

TEST(RunEnd, WallTimeLimit) {
  RunProgress p;
  p.seconds = 3.0;
  EXPECT_EQ(end_reason({0, 0.0, 20, 2.5}, p), "wall-time limit reached");
}

TEST(RunEnd, DisplacedComesFirst) {
  RunProgress p;
  p.env_steps = 100;
  p.displaced_by = graphprox::proto::LearnerIdentity();
  p.displaced_by->set_pid(42);
  p.displaced_by->set_host("h");
  const auto why = end_reason({100, 0.0, 20, 0.0}, p);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->rfind("another, older learner trains this run (", 0), 0u);
}

}  // namespace
}  // namespace gp
