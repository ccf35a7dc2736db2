// The learner's bounded inbox (learner/ingest_queue.h): oldest dropped when
// full, batches oldest first, timeouts and close() end a wait.

#include "learner/ingest_queue.h"

#include <gtest/gtest.h>

#include <thread>

namespace gp {
namespace {

using std::chrono::milliseconds;

graphprox::proto::TrajectoryChunk chunk(uint32_t id) {
  graphprox::proto::TrajectoryChunk c;
  c.set_actor_id(id);
  return c;
}

TEST(IngestQueue, AFullQueueDropsTheOldestChunk) {
  IngestQueue q(3);
  for (uint32_t i = 0; i < 3; ++i) EXPECT_EQ(q.push(chunk(i)), 0);
  EXPECT_EQ(q.push(chunk(3)), 1);
  EXPECT_EQ(q.push(chunk(4)), 1);
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  const auto out = q.pop(3, milliseconds(0));
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].actor_id(), 2u);  // 0 and 1 made room
  EXPECT_EQ(out[2].actor_id(), 4u);
}

TEST(IngestQueue, PopTakesWholeBatchesOldestFirstOrNothing) {
  IngestQueue q(8);
  q.push(chunk(0));
  q.push(chunk(1));
  EXPECT_TRUE(q.pop(3, milliseconds(20)).empty());  // not a batch yet: nothing taken
  EXPECT_EQ(q.size(), 2u);
  q.push(chunk(2));
  const auto out = q.pop(2, milliseconds(0));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].actor_id(), 0u);
  EXPECT_EQ(out[1].actor_id(), 1u);
  EXPECT_EQ(q.size(), 1u);
}

TEST(IngestQueue, AWaitingPopWakesForAPushAndForClose) {
  IngestQueue q(4);
  std::thread producer([&] {
    std::this_thread::sleep_for(milliseconds(20));
    q.push(chunk(7));
  });
  const auto got = q.pop(1, milliseconds(30000));
  producer.join();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].actor_id(), 7u);

  q.push(chunk(8));
  std::thread closer([&] {
    std::this_thread::sleep_for(milliseconds(20));
    q.close();
  });
  EXPECT_TRUE(q.pop(2, milliseconds(30000)).empty());  // closed: the wait ends empty
  closer.join();
  EXPECT_TRUE(q.pop(1, milliseconds(0)).empty());  // and stays closed
}

TEST(IngestQueue, ZeroCapacityStillHoldsOneChunk) {
  IngestQueue q(0);
  EXPECT_EQ(q.capacity(), 1u);
  q.push(chunk(1));
  EXPECT_EQ(q.push(chunk(2)), 1);
  EXPECT_EQ(q.pop(1, milliseconds(0)).at(0).actor_id(), 2u);
}

}  // namespace
}  // namespace gp
