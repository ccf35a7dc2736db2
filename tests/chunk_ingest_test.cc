// ChunkIngest, the learner's receive path after DDS: good chunks are queued,
// every refusal is counted by its reason, chunks are counted by actor, and a
// resumed run keeps its counts.

#include "learner/chunk_ingest.h"

#include <gtest/gtest.h>

#include "test_chunks.h"

namespace gp {
namespace {

using graphprox::proto::TrajectoryChunk;

class ChunkIngestTest : public ::testing::Test {
 protected:
  std::shared_ptr<const GridMap> map = test::open_6x3();
  IngestQueue queue{2};
  ChunkIngest ingest{*map, test::kTestModelHash, 2, 8, queue};
  TrajectoryChunk good = test::east_walk_chunk(*map, 4, 2);  // policy version 3
};

TEST_F(ChunkIngestTest, QueuesAGoodChunkOfAPublishedVersion) {
  ingest.set_newest_version(3);
  ingest.offer(good);
  EXPECT_EQ(ingest.received(), 1u);
  EXPECT_TRUE(ingest.dropped().empty());
  ASSERT_EQ(queue.size(), 1u);
  EXPECT_EQ(queue.pop(1, std::chrono::milliseconds(0)).front().policy_version(), 3u);
}

TEST_F(ChunkIngestTest, CountsEachRefusalByReason) {
  ingest.set_newest_version(2);
  ingest.offer(good);  // version 3 was never published
  ingest.set_newest_version(3);
  TrajectoryChunk other_map = good;
  other_map.set_map_hash(good.map_hash() + 1);
  ingest.offer(other_map);
  for (int i = 0; i < 3; ++i) ingest.offer(good);  // the queue holds 2
  const auto dropped = ingest.dropped();
  EXPECT_EQ(ingest.received(), 5u);
  EXPECT_EQ(dropped.at("future"), 1u);
  EXPECT_EQ(dropped.at("queue_full"), 1u);  // counted by the queue, reported here
  EXPECT_EQ(dropped.size(), 3u);            // and the map's reason
  EXPECT_EQ(queue.size(), 2u);
  queue.close();  // the run ends with 2 queued
  EXPECT_EQ(ingest.dropped().at("at_shutdown"), 2u);
}

TEST_F(ChunkIngestTest, CountsChunksByActorRefusedOrNot) {
  ingest.set_newest_version(3);
  TrajectoryChunk from_two = good;
  from_two.set_actor_id(2);
  ingest.offer(good);
  ingest.offer(from_two);
  from_two.set_map_hash(good.map_hash() + 1);  // refused, still received
  ingest.offer(from_two);
  const auto by_actor = ingest.received_by_actor();
  ASSERT_EQ(by_actor.size(), 2u);
  EXPECT_EQ(by_actor.at(good.actor_id()), 1u);
  EXPECT_EQ(by_actor.at(2), 2u);
}

TEST_F(ChunkIngestTest, RestoreContinuesTheCountsOfAResumedRun) {
  ingest.restore(40, {{"stale", 7}, {"future", 1}});
  ingest.set_newest_version(2);
  ingest.offer(good);  // future
  EXPECT_EQ(ingest.received(), 41u);
  EXPECT_EQ(ingest.dropped().at("stale"), 7u);
  EXPECT_EQ(ingest.dropped().at("future"), 2u);
}

}  // namespace
}  // namespace gp
