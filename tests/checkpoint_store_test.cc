// The learner's checkpoint folder (learner/checkpoint_store.h): names that
// sort by version, the newest `keep` kept, half-written files removed,
// unreadable ones skipped on resume.

#include "learner/checkpoint_store.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_support.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

graphprox::proto::Checkpoint at_version(uint64_t v) {
  graphprox::proto::Checkpoint c;
  c.set_run_id("r");
  c.set_policy_version(v);
  c.set_updates(v);
  return c;
}

using CheckpointStoreTest = test::TempDirTest;

TEST_F(CheckpointStoreTest, KeepsTheNewestAndListsThemOldestFirst) {
  CheckpointStore store(path("run"), 2);
  for (uint64_t v : {3, 12, 100}) store.save(at_version(v));
  const auto names = store.list();
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "checkpoint-000000000012.pb");  // 12 sorts before 100
  EXPECT_EQ(names[1], "checkpoint-000000000100.pb");
  const auto newest = store.newest();
  ASSERT_TRUE(newest);
  EXPECT_EQ(newest->second.policy_version(), 100u);
  EXPECT_EQ(newest->first, (fs::path(path("run")) / "checkpoints" / names[1]).string());
}

TEST_F(CheckpointStoreTest, AnUnreadableNewestFallsBackToTheOneBefore) {
  CheckpointStore store(path("run"), 5);
  store.save(at_version(1));
  const std::string broken = store.save(at_version(2));
  std::ofstream(broken, std::ios::trunc) << "\x0a\xff\xff\xff";  // a length past the end
  const auto newest = store.newest();
  ASSERT_TRUE(newest);
  EXPECT_EQ(newest->second.policy_version(), 1u);
}

TEST_F(CheckpointStoreTest, AHalfWrittenCheckpointIsRemovedAndOtherFilesKept) {
  const fs::path dir = fs::path(path("run")) / "checkpoints";
  fs::create_directories(dir);
  std::ofstream(dir / "checkpoint-000000000007.pb.tmp.4242") << "half";
  std::ofstream(dir / "notes.txt") << "mine";
  CheckpointStore store(path("run"), 3);
  EXPECT_FALSE(fs::exists(dir / "checkpoint-000000000007.pb.tmp.4242"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_TRUE(store.list().empty());
  EXPECT_FALSE(store.newest());
}

}  // namespace
}  // namespace gp
