// GAE against hand-computed values: a chained sequence with a chunk-end
// bootstrap, an arrival (termination, no bootstrap), a time-limit end
// (bootstrap from the final state), robots already done (masked), and robots
// that are independent of each other.

#include "learner/gae.h"

#include <gtest/gtest.h>

#include <vector>

namespace gp {
namespace {

constexpr float kGamma = 0.9f, kLambda = 0.5f;

struct Case {
  int robots = 1;
  std::vector<float> rewards, values, next_values;
  std::vector<uint8_t> active, terminal, breaks;
  std::vector<float> adv, ret;

  void run() {
    GaeInputs in;
    in.transitions = static_cast<int>(breaks.size());
    in.robots = robots;
    in.rewards = rewards.data();
    in.values = values.data();
    in.next_values = next_values.data();
    in.active = active.data();
    in.terminal = terminal.data();
    in.breaks = breaks.data();
    adv.assign(rewards.size(), -99.0f);
    ret.assign(rewards.size(), -99.0f);
    compute_gae(in, kGamma, kLambda, adv.data(), ret.data());
  }
};

// One robot, r = 1, 2, 3, V(s) = 0.5, 1, 1.5, and V of the state after the
// last step 2 (the chunk ends there: bootstrap).
Case chained() {
  Case c;
  c.rewards = {1, 2, 3};
  c.values = {0.5f, 1.0f, 1.5f};
  c.next_values = {1.0f, 1.5f, 2.0f};
  c.active = {1, 1, 1};
  c.terminal = {0, 0, 0};
  c.breaks = {0, 0, 1};
  return c;
}

TEST(Gae, ChainedStepsWithChunkEndBootstrap) {
  Case c = chained();
  c.run();
  // delta2 = 3 + 0.9 * 2 - 1.5 = 3.3
  // delta1 = 2 + 0.9 * 1.5 - 1 = 2.35, A1 = 2.35 + 0.45 * 3.3 = 3.835
  // delta0 = 1 + 0.9 * 1 - 0.5 = 1.4,  A0 = 1.4 + 0.45 * 3.835 = 3.12575
  EXPECT_NEAR(c.adv[2], 3.3f, 1e-5);
  EXPECT_NEAR(c.adv[1], 3.835f, 1e-5);
  EXPECT_NEAR(c.adv[0], 3.12575f, 1e-5);
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(c.ret[j], c.adv[j] + c.values[j], 1e-6);
}

TEST(Gae, ArrivalTerminatesWithoutBootstrapAndMasksTheDoneRobot) {
  Case c = chained();
  c.terminal = {0, 1, 1};  // arrives in step 1: done in the next state
  c.active = {1, 1, 0};    // done before step 2
  c.rewards[2] = 5.0f;     // whatever a done robot's step says, it is ignored
  c.run();
  EXPECT_NEAR(c.adv[1], 2.0f - 1.0f, 1e-6);  // r - V(s), V(next) ignored
  EXPECT_NEAR(c.adv[0], 1.4f + 0.45f * 1.0f, 1e-6);
  EXPECT_EQ(c.adv[2], 0.0f);
  EXPECT_EQ(c.ret[2], c.values[2]);
}

TEST(Gae, TimeLimitBootstrapsFromTheFinalStateAndRestarts) {
  Case c = chained();
  c.next_values[1] = 4.0f;  // V(final state of the episode ended at step 1)
  c.breaks = {0, 1, 1};     // step 2 is a new episode
  c.run();
  EXPECT_NEAR(c.adv[2], 3.3f, 1e-5);              // unaffected by the old episode
  EXPECT_NEAR(c.adv[1], 2 + 0.9f * 4 - 1, 1e-5);  // 4.6
  EXPECT_NEAR(c.adv[0], 1.4f + 0.45f * 4.6f, 1e-5);
}

TEST(Gae, TerminalEpisodeEndDoesNotBootstrap) {
  Case c = chained();
  c.next_values[1] = 4.0f;  // must not be used
  c.terminal = {0, 1, 0};
  c.breaks = {0, 1, 1};
  c.run();
  EXPECT_NEAR(c.adv[1], 1.0f, 1e-6);
  EXPECT_NEAR(c.adv[0], 1.85f, 1e-6);
}

TEST(Gae, RobotsAreIndependent) {
  // Robot 0 as in `chained`, robot 1 arrives in step 0 and is done after.
  Case one = chained();
  one.run();
  Case c;
  c.robots = 2;
  c.rewards = {1, 1, 2, 7, 3, 7};
  c.values = {0.5f, 0.2f, 1.0f, 9.0f, 1.5f, 9.0f};
  c.next_values = {1.0f, 9.0f, 1.5f, 9.0f, 2.0f, 9.0f};
  c.active = {1, 1, 1, 0, 1, 0};
  c.terminal = {0, 1, 0, 1, 0, 1};
  c.breaks = {0, 0, 1};
  c.run();
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(c.adv[j * 2], one.adv[j], 1e-6);
  EXPECT_NEAR(c.adv[1], 1.0f - 0.2f, 1e-6);
  EXPECT_EQ(c.adv[3], 0.0f);
  EXPECT_EQ(c.adv[5], 0.0f);
}

}  // namespace
}  // namespace gp
