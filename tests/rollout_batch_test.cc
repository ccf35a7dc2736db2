// RolloutBatch: scenes and transitions rebuilt from chunks, with the final
// state of an episode as the bootstrap scene, terminal flags for arrivals and
// all-done ends, and breaks at episode and chunk ends.

#include "learner/rollout_batch.h"

#include <gtest/gtest.h>

#include "test_chunks.h"

namespace gp {
namespace {

using graphprox::proto::TrajectoryChunk;

TEST(RolloutBatch, ChunkBecomesScenesAndTransitions) {
  const auto map = test::open_6x3();
  TrajectoryChunk c = test::east_walk_chunk(*map, 3, 2);
  // Robot 1 is done from state 2 on (it does not act in step 2).
  c.mutable_done()->at(2 * 2 + 1) = 1;
  c.mutable_done()->at(3 * 2 + 1) = 1;
  RolloutBatch b(2);
  b.add(c);
  EXPECT_EQ(b.num_chunks(), 1);
  EXPECT_EQ(b.num_scenes(), 4);
  EXPECT_EQ(b.num_transitions(), 3);
  EXPECT_EQ(b.active_samples(), 5);
  EXPECT_EQ(b.state_scene, (std::vector<int32_t>{0, 1, 2}));
  EXPECT_EQ(b.next_scene, (std::vector<int32_t>{1, 2, 3}));
  EXPECT_EQ(b.breaks, (std::vector<uint8_t>{0, 0, 1}));
  EXPECT_EQ(b.active, (std::vector<uint8_t>{1, 1, 1, 1, 1, 0}));
  EXPECT_EQ(b.terminal, (std::vector<uint8_t>{0, 0, 0, 1, 0, 1}));
  const SceneView s2 = b.scene(2);
  EXPECT_EQ(s2.positions[0], 2);
  EXPECT_EQ(s2.positions[1], 8);
  EXPECT_EQ(s2.goals[1], 11);
  EXPECT_EQ(s2.done[1], 1);
  EXPECT_EQ(b.actions[4], kEast);
  EXPECT_FLOAT_EQ(b.log_probs[4], -0.5f);
  EXPECT_EQ(b.policy_version[0], 3u);
}

TEST(RolloutBatch, EpisodeEndsPointAtTheirFinalState) {
  const auto map = test::open_6x3();
  TrajectoryChunk c = test::east_walk_chunk(*map, 4, 2);
  // Step 1 ends a time-limited episode (robot 0 done in the final state),
  // step 3 one where every robot arrived.
  auto* cut = c.add_episode_ends();
  cut->set_step(1);
  cut->set_truncated(true);
  cut->add_final_positions(5);
  cut->add_final_positions(8);
  cut->mutable_final_done()->assign({'\1', '\0'});
  auto* all = c.add_episode_ends();
  all->set_step(3);
  all->set_truncated(false);
  all->add_final_positions(5);
  all->add_final_positions(11);
  all->add_final_goals(5);
  all->add_final_goals(11);
  all->mutable_final_done()->assign({'\1', '\1'});
  RolloutBatch b(2);
  b.add(c);
  EXPECT_EQ(b.num_scenes(), 5 + 2);
  EXPECT_EQ(b.next_scene, (std::vector<int32_t>{1, 5, 3, 6}));
  EXPECT_EQ(b.breaks, (std::vector<uint8_t>{0, 1, 0, 1}));
  EXPECT_EQ(b.terminal, (std::vector<uint8_t>{0, 0, 1, 0, 0, 0, 1, 1}));
  EXPECT_EQ(b.scene(5).positions[0], 5);
  EXPECT_EQ(b.scene(5).goals[1], 11);  // goals[step] when final_goals is empty
  EXPECT_EQ(b.scene(6).done[1], 1);
  // A second chunk appends after the first.
  b.add(test::east_walk_chunk(*map, 2, 2));
  EXPECT_EQ(b.num_transitions(), 6);
  EXPECT_EQ(b.state_scene[4], 7);
  EXPECT_EQ(b.next_scene[5], 9);
  b.clear();
  EXPECT_EQ(b.num_transitions(), 0);
  EXPECT_EQ(b.num_scenes(), 0);
}

// The held flags of each state reach its scene and its robot entries; a
// chunk without them, and an episode's final state, hold no robot back.
TEST(RolloutBatch, HeldFlagsReachTheirScenes) {
  const auto map = test::open_6x3();
  TrajectoryChunk c = test::east_walk_chunk(*map, 3, 2);
  c.mutable_held()->assign(4 * 2, '\0');
  (*c.mutable_held())[2 * 2 + 1] = 1;  // robot 1 in state 2
  auto* end = c.add_episode_ends();
  end->set_step(1);
  end->set_truncated(true);
  end->add_final_positions(4);
  end->add_final_positions(10);
  end->mutable_final_done()->assign(2, '\0');
  RolloutBatch b(2);
  b.add(c);
  b.add(test::east_walk_chunk(*map, 3, 2));
  ASSERT_EQ(b.num_scenes(), 4 + 1 + 4);
  for (int s = 0; s < b.num_scenes(); ++s) {
    for (int i = 0; i < 2; ++i) {
      const bool expected = s == 2 && i == 1;
      EXPECT_EQ(b.scene(s).held[i], expected ? 1 : 0) << "scene " << s << " robot " << i;
    }
  }
  EXPECT_EQ(b.next_scene[1], 4);  // the final state, held flags 0
  // Each robot entry carries its state's flag (the trainer weighs held labels).
  ASSERT_EQ(b.held.size(), static_cast<size_t>(b.robot_entries()));
  for (int j = 0; j < b.num_transitions(); ++j) {
    for (int i = 0; i < 2; ++i) {
      const bool expected = j == 2 && i == 1;
      EXPECT_EQ(b.held[static_cast<size_t>(b.robot_begin[j] + i)], expected ? 1 : 0)
          << "transition " << j << " robot " << i;
    }
  }
}

TEST(RolloutBatch, RejectsAnotherRobotCount) {
  const auto map = test::open_6x3();
  RolloutBatch b(3);
  EXPECT_THROW(b.add(test::east_walk_chunk(*map, 2, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace gp
