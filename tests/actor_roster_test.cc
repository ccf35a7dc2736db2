// The learner's actor roster (learner/actor_roster.h): joins, restarts under
// the same id, lost after the timeout and alive again with the next heartbeat.

#include "learner/actor_roster.h"

#include <gtest/gtest.h>

namespace gp {
namespace {

using Clock = ActorRoster::Clock;
using std::chrono::milliseconds;

graphprox::proto::Heartbeat heartbeat(uint32_t actor, uint32_t pid,
                                      graphprox::proto::ActorRunState state) {
  graphprox::proto::Heartbeat h;
  h.set_actor_id(actor);
  h.set_pid(pid);
  h.set_host("h");
  h.set_state(state);
  h.set_chunks_sent(7);
  return h;
}

graphprox::proto::Status report(ActorRoster& roster, Clock::time_point now) {
  graphprox::proto::Status s;
  roster.report(s, now);
  return s;
}

TEST(ActorRoster, ReportsEachActorWithItsHeartbeatState) {
  ActorRoster roster(5.0);
  const Clock::time_point t0 = Clock::now();
  roster.heard(heartbeat(2, 20, graphprox::proto::running), t0);
  roster.heard(heartbeat(1, 10, graphprox::proto::waiting_for_weights), t0);
  const auto s = report(roster, t0 + milliseconds(500));
  ASSERT_EQ(s.actors_size(), 2);
  EXPECT_EQ(s.actors(0).actor_id(), 1u);  // by id
  EXPECT_EQ(s.actors(0).state(), graphprox::proto::waiting_for_weights);
  EXPECT_EQ(s.actors(1).state(), graphprox::proto::running);
  EXPECT_TRUE(s.actors(1).alive());
  EXPECT_DOUBLE_EQ(s.actors(1).silent_s(), 0.5);
  EXPECT_EQ(s.actors(1).chunks_sent(), 7u);
  EXPECT_EQ(s.actors_alive(), 2u);
  EXPECT_EQ(s.actors_lost(), 0u);
}

TEST(ActorRoster, CountsANewPidUnderTheSameIdAsARestart) {
  ActorRoster roster(5.0);
  const Clock::time_point t0 = Clock::now();
  roster.heard(heartbeat(1, 10, graphprox::proto::running), t0);
  roster.heard(heartbeat(1, 10, graphprox::proto::running), t0);
  roster.heard(heartbeat(1, 11, graphprox::proto::running), t0);
  const auto s = report(roster, t0);
  ASSERT_EQ(s.actors_size(), 1);
  EXPECT_EQ(s.actors(0).restarts(), 1u);
  EXPECT_EQ(s.actors(0).pid(), 11u);
  EXPECT_EQ(s.actor_restarts(), 1u);
}

TEST(ActorRoster, SilentActorIsLostUntilItsNextHeartbeat) {
  ActorRoster roster(5.0);
  const Clock::time_point t0 = Clock::now();
  roster.heard(heartbeat(1, 10, graphprox::proto::running), t0);
  auto s = report(roster, t0 + milliseconds(6000));
  ASSERT_EQ(s.actors_size(), 1);
  EXPECT_FALSE(s.actors(0).alive());
  EXPECT_EQ(s.actors(0).state(), graphprox::proto::lost);
  EXPECT_EQ(s.actors_lost(), 1u);
  EXPECT_EQ(s.actors_alive(), 0u);
  roster.heard(heartbeat(1, 10, graphprox::proto::running), t0 + milliseconds(7000));
  s = report(roster, t0 + milliseconds(7000));
  EXPECT_TRUE(s.actors(0).alive());
  EXPECT_EQ(s.actors(0).state(), graphprox::proto::running);
  EXPECT_EQ(s.actors_lost(), 0u);
}

}  // namespace
}  // namespace gp
