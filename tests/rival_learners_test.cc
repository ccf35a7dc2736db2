// Which of two learners on one partition keeps the run
// (learner/rival_learners.h); the processes themselves are in
// train_launcher_test.

#include "learner/rival_learners.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace gp {
namespace {

LearnerIdentity identity(uint64_t instance, uint64_t started_ms) {
  LearnerIdentity l;
  l.set_host("h");
  l.set_pid(42);
  l.set_instance(instance);
  l.set_started_unix_ms(started_ms);
  l.set_run_dir("runs/x");
  return l;
}

graphprox::proto::Status status_of(const LearnerIdentity& l, bool finished = false) {
  graphprox::proto::Status s;
  *s.mutable_learner() = l;
  s.set_finished(finished);
  return s;
}

TEST(RivalLearners, ThisLearnerIsNamedAndUnique) {
  const LearnerIdentity a = this_learner("runs/a"), b = this_learner("runs/a");
  EXPECT_EQ(a.pid(), static_cast<uint32_t>(getpid()));
  EXPECT_NE(a.instance(), 0u);
  EXPECT_NE(a.instance(), b.instance());
  EXPECT_GT(a.started_unix_ms(), 0u);
  EXPECT_EQ(a.run_dir(), "runs/a");
  EXPECT_FALSE(a.host().empty());
}

TEST(RivalLearners, OnlyAnotherLiveNamedLearnerIsARival) {
  const LearnerIdentity me = identity(1, 100), other = identity(2, 50);
  EXPECT_TRUE(is_rival(status_of(other), me));
  EXPECT_FALSE(is_rival(status_of(me), me));               // my own status
  EXPECT_FALSE(is_rival(status_of(other, true), me));      // finished
  EXPECT_FALSE(is_rival(graphprox::proto::Status(), me));  // no identity (tools, old builds)
  EXPECT_FALSE(is_rival(status_of(identity(0, 50)), me));
}

TEST(RivalLearners, TheOlderKeepsTheRunAndBothSidesAgree) {
  const LearnerIdentity old = identity(9, 100), young = identity(3, 200);
  EXPECT_TRUE(keeps_run(old, young));
  EXPECT_FALSE(keeps_run(young, old));
  const LearnerIdentity twin_a = identity(3, 100), twin_b = identity(9, 100);  // same millisecond
  EXPECT_NE(keeps_run(twin_a, twin_b), keeps_run(twin_b, twin_a));
}

// A killed learner's last status stays readable until its DDS lease ends:
// only a live rival counts.
TEST(RivalLearners, ADeadLearnersLeftoverStatusIsNoRival) {
  LearnerIdentity me = this_learner("runs/me");
  LearnerIdentity dead = identity(7, 50), alive = identity(8, 50), remote = identity(9, 50);
  dead.set_host(me.host());
  dead.set_pid(999999999);  // above any pid_max: no such process
  alive.set_host(me.host());
  alive.set_pid(static_cast<uint32_t>(getpid()));
  remote.set_host(me.host() + "-elsewhere");
  RivalWatch watch(me);
  EXPECT_FALSE(watch.live_rival(status_of(dead)));
  EXPECT_FALSE(watch.live_rival(status_of(dead)));
  ASSERT_TRUE(watch.live_rival(status_of(alive)));  // this host, running: at once
  EXPECT_EQ(watch.live_rival(status_of(alive))->instance(), 8u);
  EXPECT_FALSE(watch.live_rival(status_of(remote)));  // another host: its first status may be old
  EXPECT_TRUE(watch.live_rival(status_of(remote)));   // a second one shows it alive
  EXPECT_FALSE(watch.live_rival(status_of(me)));
}

TEST(RivalLearners, DescribeNamesPidHostStartAndFolder) {
  const std::string d = describe(identity(1, 1765894931000));
  EXPECT_EQ(d, "pid 42 on host h, running since 2025-12-16T14:22:11Z, run dir runs/x");
}

}  // namespace
}  // namespace gp
