// ChunkValidator: a good chunk passes; each kind of bad chunk is rejected
// with its reason key.

#include "learner/chunk_validator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "test_chunks.h"

namespace gp {
namespace {

using graphprox::proto::TrajectoryChunk;

class ChunkValidatorTest : public ::testing::Test {
 protected:
  std::shared_ptr<const GridMap> map = test::open_6x3();
  ChunkValidator validator{*map, test::kTestModelHash, 2, 8};
  TrajectoryChunk good = test::east_walk_chunk(*map, 4, 2);

  // Applies `damage` to a copy of the good chunk and expects `reason`.
  void expect_rejected(const std::function<void(TrajectoryChunk&)>& damage,
                       const std::string& reason) {
    TrajectoryChunk c = good;
    damage(c);
    const auto r = validator.check(c);
    ASSERT_TRUE(r.has_value()) << "expected rejection '" << reason << "'";
    EXPECT_EQ(drop_reason_name(r->reason), reason) << r->detail;
    EXPECT_FALSE(r->detail.empty());
  }
};

void add_end(TrajectoryChunk& c, uint32_t step) {
  auto* e = c.add_episode_ends();
  e->set_step(step);
  e->set_truncated(true);
  e->add_final_positions(4);
  e->add_final_positions(10);
  e->mutable_final_done()->assign(2, '\0');
}

TEST_F(ChunkValidatorTest, AcceptsAGoodChunkWithEpisodeEnds) {
  EXPECT_FALSE(validator.check(good).has_value());
  add_end(good, 1);
  add_end(good, 3);
  EXPECT_FALSE(validator.check(good).has_value());
}

TEST_F(ChunkValidatorTest, RejectsAnotherMap) {
  expect_rejected([](TrajectoryChunk& c) { c.set_map_hash(c.map_hash() ^ 1); }, "map_hash");
}

TEST_F(ChunkValidatorTest, RejectsAnotherModel) {
  expect_rejected([](TrajectoryChunk& c) { c.set_model_hash(c.model_hash() ^ 1); }, "model_hash");
  expect_rejected([](TrajectoryChunk& c) { c.clear_model_hash(); }, "model_hash");
}

TEST_F(ChunkValidatorTest, RejectsAnotherRobotCount) {
  expect_rejected([](TrajectoryChunk& c) { c.set_num_robots(3); }, "robots");
}

TEST_F(ChunkValidatorTest, RejectsNoStepsOrTooMany) {
  expect_rejected([](TrajectoryChunk& c) { c.set_steps(0); }, "oversize");
  expect_rejected([](TrajectoryChunk& c) { c.set_steps(9); }, "oversize");
}

TEST_F(ChunkValidatorTest, RejectsEveryArrayOfTheWrongLength) {
  expect_rejected([](TrajectoryChunk& c) { c.mutable_positions()->RemoveLast(); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.add_goals(0); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.mutable_done()->pop_back(); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.mutable_actions()->push_back('\0'); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.mutable_log_probs()->RemoveLast(); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.mutable_values()->RemoveLast(); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.add_rewards(0.0f); }, "size");
  // steps says 3 but every array holds 4 steps.
  expect_rejected([](TrajectoryChunk& c) { c.set_steps(3); }, "size");
}

TEST_F(ChunkValidatorTest, RejectsNodesOffTheMap) {
  expect_rejected([](TrajectoryChunk& c) { c.set_positions(3, 18); }, "node");
  expect_rejected([](TrajectoryChunk& c) { c.set_positions(0, -1); }, "node");
  expect_rejected([](TrajectoryChunk& c) { c.set_goals(5, 1000); }, "node");
}

TEST_F(ChunkValidatorTest, RejectsActionsOutsideZeroToFour) {
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_actions())[2] = 5; }, "action");
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_actions())[0] = '\xff'; }, "action");
}

TEST_F(ChunkValidatorTest, ExpertLabelsAreActionsOrNoLabel) {
  good.mutable_expert_actions()->assign(4 * 2, '\x02');  // T * N
  validator.expect_expert_actions();
  EXPECT_FALSE(validator.check(good).has_value());
  (*good.mutable_expert_actions())[3] = static_cast<char>(kNoLabel);
  EXPECT_FALSE(validator.check(good).has_value()) << "255 is a state without a label";
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_expert_actions())[1] = 5; }, "action");
  expect_rejected([](TrajectoryChunk& c) { c.mutable_expert_actions()->pop_back(); }, "size");
  // Taken actions have no such value.
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_actions())[1] = '\xff'; }, "action");
}

TEST_F(ChunkValidatorTest, PrioritisedPlanLabelsAreFlaggedPerRobotAndStep) {
  good.mutable_expert_actions()->assign(4 * 2, '\x02');
  validator.expect_expert_actions();
  validator.expect_expert_planned();
  expect_rejected([](TrajectoryChunk&) {}, "size");  // missing
  good.mutable_expert_planned()->assign(4 * 2, '\x01');
  (*good.mutable_expert_planned())[5] = 0;
  EXPECT_FALSE(validator.check(good).has_value());
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_expert_planned())[2] = 2; }, "flag");
  expect_rejected([](TrajectoryChunk& c) { c.mutable_expert_planned()->pop_back(); }, "size");
}

TEST_F(ChunkValidatorTest, RejectsDoneFlagsOtherThanZeroOrOne) {
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_done())[1] = 2; }, "flag");
}

TEST_F(ChunkValidatorTest, RejectsNonFiniteNumbers) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  expect_rejected([&](TrajectoryChunk& c) { c.set_log_probs(1, nan); }, "non_finite");
  expect_rejected([&](TrajectoryChunk& c) { c.set_values(2, inf); }, "non_finite");
  expect_rejected([&](TrajectoryChunk& c) { c.set_rewards(3, -inf); }, "non_finite");
  expect_rejected([&](TrajectoryChunk& c) { c.set_log_probs(0, 0.5f); }, "non_finite");
}

TEST_F(ChunkValidatorTest, RejectsBadEpisodeEnds) {
  expect_rejected([](TrajectoryChunk& c) { add_end(c, 4); }, "episode_end");  // step >= T
  expect_rejected(
      [](TrajectoryChunk& c) {
        add_end(c, 2);
        add_end(c, 1);  // out of order
      },
      "episode_end");
  expect_rejected(
      [](TrajectoryChunk& c) {
        add_end(c, 1);
        c.mutable_episode_ends(0)->mutable_final_positions()->RemoveLast();
      },
      "episode_end");
  expect_rejected(
      [](TrajectoryChunk& c) {
        add_end(c, 1);
        c.mutable_episode_ends(0)->set_final_positions(1, 99);
      },
      "episode_end");
  expect_rejected(
      [](TrajectoryChunk& c) {
        add_end(c, 1);
        (*c.mutable_episode_ends(0)->mutable_final_done())[0] = 7;
      },
      "episode_end");
  expect_rejected(
      [](TrajectoryChunk& c) {
        add_end(c, 1);
        c.mutable_episode_ends(0)->add_final_goals(0);  // 1 goal for 2 robots
      },
      "episode_end");
  expect_rejected(
      [](TrajectoryChunk& c) {
        add_end(c, 1);
        c.mutable_episode_ends(0)->mutable_metrics()->set_mean_return(std::nan(""));
      },
      "non_finite");
}

// A model that holds robots back from unsafe goals: every state carries a
// flag per robot, 0 or 1, and a chunk without them is refused; a model that
// does not refuses chunks that carry them.
TEST_F(ChunkValidatorTest, HeldFlagsComeWithEveryStateWhenTheModelReadsThem) {
  good.mutable_held()->assign(5 * 2, '\0');  // (T + 1) * N
  (*good.mutable_held())[3] = 1;
  expect_rejected([](TrajectoryChunk&) {}, "size");
  validator.expect_held();
  EXPECT_FALSE(validator.check(good).has_value());
  expect_rejected([](TrajectoryChunk& c) { c.mutable_held()->pop_back(); }, "size");
  expect_rejected([](TrajectoryChunk& c) { c.clear_held(); }, "size");
  expect_rejected([](TrajectoryChunk& c) { (*c.mutable_held())[4] = 2; }, "flag");
}

}  // namespace
}  // namespace gp
