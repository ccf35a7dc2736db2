// Bad input on the wire, sent by another process (tests/wire_attacker.cc) into
// a real training run over real DDS on loopback: every kind is refused and
// counted by reason (the learner's status, the actor's heartbeat), nothing
// crashes, and the model trains on with finite losses and the actor on the
// learner's weights, never the attacker's.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dds_run_fixture.h"
#include "run_watcher.h"
#include "test_support.h"
#include "util/child_process.h"

namespace gp {
namespace {

using gp::test::slurp;

using graphprox::proto::Heartbeat;
using graphprox::proto::Status;
using std::chrono::milliseconds;

using test::kBin;
const std::string kAttacker = WIRE_ATTACKER;
constexpr double kWait = 90.0;  // seconds: only bounds a hung run

uint64_t count(const google::protobuf::Map<std::string, uint64_t>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? 0 : it->second;
}

class WireInputTest : public test::DdsRunTest {
 protected:
  void SetUp() override {
    test::DdsRunTest::SetUp();
    run_id_ = test::test_run_id("wire");
    config_ =
        write("run.textproto", small_config_text("batch_chunks: 4 epochs: 1 minibatches: 2",
                                                 "transport { max_weights_bytes: 8388608 }\n"));
    watcher_ = std::make_unique<test::RunWatcher>(run_id_, domain_);
  }
  ChildProcess attacker(const std::string& mode) {
    return ChildProcess({kAttacker, mode, "--config", config_, "--domain", std::to_string(domain_)},
                        {{}, "", /*capture_stdout=*/true});
  }
  std::string logs() const { return slurp(path("learner.log")) + slurp(path("actor.log")); }

  std::string config_;
  std::unique_ptr<test::RunWatcher> watcher_;
};

TEST_F(WireInputTest, EveryKindOfBadInputIsRefusedAndCountedAndTrainingGoesOn) {
  ChildProcess learner({kBin + "/graphprox-learner", "--config", config_, "--run-dir", path("run")},
                       {env_, path("learner.log")});
  ChildProcess actor({kBin + "/graphprox-actor", "--config", config_, "--actor-id", "0"},
                     {env_, path("actor.log")});
  ASSERT_TRUE(watcher_->wait_status([](const Status& s) { return s.updates() >= 1; }, kWait))
      << logs();

  ChildProcess chunks = attacker("chunks");
  ASSERT_TRUE(chunks.wait_for_line("sent", milliseconds(120000))) << logs();
  // Every reason the attacker caused, with how often (stale is at least 1:
  // the real actor may also fall behind).
  const std::map<std::string, uint64_t> expected = {{"transport_malformed", 1},
                                                    {"transport_run_id", 1},
                                                    {"transport_oversize", 1},
                                                    {"transport_unknown_kind", 1},
                                                    {"transport_wrong_kind", 1},
                                                    {"map_hash", 1},
                                                    {"model_hash", 1},
                                                    {"non_finite", 2},
                                                    {"node", 1},
                                                    {"action", 1},
                                                    {"size", 1},
                                                    {"robots", 1},
                                                    {"oversize", 1},
                                                    {"future", 2},
                                                    {"transport_duplicate", 1},
                                                    {"transport_reordered", 1}};
  const auto all_counted = [&](const Status& s) {
    for (const auto& [reason, n] : expected)
      if (count(s.dropped(), reason) < n) return false;
    return count(s.dropped(), "stale") >= 1;
  };
  ASSERT_TRUE(watcher_->wait_status(all_counted, kWait))
      << watcher_->status->DebugString() << logs();
  // The attacker's own inputs are counted once each, never more.
  watcher_->wait_status([](const Status&) { return false; }, 2.0);
  const Status after = *watcher_->status;
  for (const auto& [reason, n] : expected) EXPECT_EQ(count(after.dropped(), reason), n) << reason;
  EXPECT_EQ(count(after.dropped(), "transport_gap"), 0u);

  // Training goes on, with finite losses; the actor never took the attacker's weights.
  ChildProcess weights = attacker("weights");
  ASSERT_TRUE(weights.wait_for_line("sent", milliseconds(120000))) << logs();
  const auto beat = watcher_->wait_heartbeat(
      [](const Heartbeat& h) {
        return count(h.dropped(), "transport_malformed") >= 1 &&
               count(h.dropped(), "transport_run_id") >= 1 &&
               count(h.dropped(), "transport_oversize") >= 1 &&
               count(h.dropped(), "weights_invalid") >= 1;
      },
      kWait);
  ASSERT_TRUE(beat) << watcher_->last_heartbeat[0].DebugString() << logs();
  const uint64_t updates = after.updates();
  ASSERT_TRUE(
      watcher_->wait_status([&](const Status& s) { return s.updates() >= updates + 3; }, kWait))
      << watcher_->status->DebugString() << watcher_->last_heartbeat[0].DebugString() << logs();
  const Status& s = *watcher_->status;
  EXPECT_TRUE(std::isfinite(s.policy_loss()) && std::isfinite(s.value_loss()) &&
              std::isfinite(s.entropy()) && std::isfinite(s.grad_norm()));
  const auto last =
      watcher_->wait_heartbeat([](const Heartbeat& h) { return h.actor_id() == 0; }, kWait);
  ASSERT_TRUE(last);
  EXPECT_LT(last->policy_version(), 1000000u);
  EXPECT_GT(last->policy_version(), after.policy_version());

  chunks.signal(SIGTERM);
  weights.signal(SIGTERM);
  learner.signal(SIGTERM);
  const auto le = learner.wait_for(milliseconds(60000));
  ASSERT_TRUE(le);
  EXPECT_TRUE(le->exited && le->status == 0) << le->describe() << logs();
  const auto ae = actor.wait_for(milliseconds(60000));
  ASSERT_TRUE(ae);
  EXPECT_TRUE(ae->exited && ae->status == 0) << ae->describe();
  EXPECT_TRUE(std::filesystem::exists(path("run/policy.pt")));
}

}  // namespace
}  // namespace gp
