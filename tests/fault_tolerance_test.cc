// Faults in a real training run (graphprox-learner and graphprox-actor
// processes over real DDS on loopback, a domain and run id per test):
// an actor killed with SIGKILL is reported lost while the learner trains on,
// and a restarted one rejoins with the newest weights; `graphprox train`
// restarts a killed actor itself and counts it; a learner killed with SIGKILL
// resumes from its newest checkpoint while the actors keep their weights and
// carry on without a restart; a learner killed in the middle of a checkpoint
// write resumes from the last complete one. Budgets are environment steps;
// timeouts only bound a hung run. The rejoin times are printed, not asserted.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "checkpoint.pb.h"
#include "dds_run_fixture.h"
#include "run_watcher.h"
#include "test_support.h"
#include "util/atomic_file.h"
#include "util/child_process.h"

namespace gp {
namespace {

using gp::test::slurp;

namespace fs = std::filesystem;
using graphprox::proto::Checkpoint;
using graphprox::proto::Heartbeat;
using graphprox::proto::Status;
using std::chrono::milliseconds;

using test::kBin;
constexpr double kWait = 90.0;  // seconds: only bounds a hung run

class FaultTest : public test::DdsRunTest {
 protected:
  void SetUp() override {
    test::DdsRunTest::SetUp();
    run_id_ = test::test_run_id("fault");
    config_ = write("run.textproto", small_config_text("batch_chunks: 4 epochs: 1 minibatches: 2"));
    run_dir_ = path("run");
    watcher_ = std::make_unique<test::RunWatcher>(run_id_, domain_);
  }

  ChildProcess learner(const std::vector<std::string>& extra, const std::string& log,
                       std::vector<std::string> env = {}) {
    std::vector<std::string> argv = {kBin + "/graphprox-learner", "--config", config_, "--run-dir",
                                     run_dir_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    env.insert(env.end(), env_.begin(), env_.end());
    return ChildProcess(argv, {env, path(log)});
  }
  ChildProcess actor(int id, const std::string& log) {
    return ChildProcess(
        {kBin + "/graphprox-actor", "--config", config_, "--actor-id", std::to_string(id)},
        {env_, path(log)});
  }
  std::string logs() const {
    std::string all;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().extension() == ".log")
        all += "--- " + e.path().filename().string() + "\n" + slurp(e.path().string());
    return all;
  }
  static void expect_clean_exit(ChildProcess& p, const std::string& what) {
    const auto e = p.wait_for(milliseconds(60000));
    ASSERT_TRUE(e) << what << " did not exit";
    EXPECT_TRUE(e->exited && e->status == 0) << what << ": " << e->describe();
  }
  std::vector<std::string> checkpoints() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(run_dir_ + "/checkpoints"))
      names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static bool is_final_checkpoint(const std::string& name) {
    return name.size() > 3 && name.compare(name.size() - 3, 3, ".pb") == 0;
  }
  Checkpoint read_checkpoint(const std::string& name) const {
    Checkpoint c;
    EXPECT_TRUE(c.ParseFromString(read_file(run_dir_ + "/checkpoints/" + name))) << name;
    return c;
  }

  std::string config_, run_dir_;
  std::unique_ptr<test::RunWatcher> watcher_;
};

TEST_F(FaultTest, KilledActorIsReportedLostAndARestartedOneRejoinsWithTheNewestWeights) {
  ChildProcess l = learner({"--actor-timeout", "2"}, "learner.log");
  ChildProcess a0 = actor(0, "actor0.log");
  ChildProcess a1 = actor(1, "actor1.log");
  ASSERT_TRUE(watcher_->wait_status(
      [](const Status& s) { return s.updates() >= 3 && s.actors_alive() == 2; }, kWait))
      << logs();

  a1.signal(SIGKILL);
  ASSERT_TRUE(a1.wait_for(milliseconds(10000)));
  ASSERT_TRUE(watcher_->wait_status([](const Status& s) { return s.actors_lost() == 1; }, kWait))
      << logs();
  const auto lost = watcher_->actor(1);
  ASSERT_TRUE(lost);
  EXPECT_FALSE(lost->alive());
  EXPECT_EQ(lost->state(), graphprox::proto::lost);
  EXPECT_TRUE(watcher_->actor(0)->alive());
  // The learner trains on with the other actor.
  const uint64_t updates_at_loss = watcher_->status->updates();
  ASSERT_TRUE(watcher_->wait_status(
      [&](const Status& s) { return s.updates() >= updates_at_loss + 3; }, kWait))
      << logs();

  const uint64_t version_at_restart = watcher_->status->policy_version();
  const auto started = std::chrono::steady_clock::now();
  ChildProcess again = actor(1, "actor1-again.log");
  const auto beat = watcher_->wait_heartbeat(
      [&](const Heartbeat& h) {
        return h.actor_id() == 1 && h.pid() == static_cast<uint32_t>(again.pid()) &&
               h.first_weights_s() > 0;
      },
      kWait);
  ASSERT_TRUE(beat) << logs();
  EXPECT_GE(beat->policy_version(), version_at_restart);
  const double seen_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf(
      "rejoin: the restarted actor held version %llu (the learner's status said %llu "
      "at the restart) %.3f s after its process started; its heartbeat saying so arrived "
      "%.2f s after the process was started (heartbeats every 1 s)\n",
      static_cast<unsigned long long>(beat->policy_version()),
      static_cast<unsigned long long>(version_at_restart), beat->first_weights_s(), seen_s);
  ::testing::Test::RecordProperty("rejoin_s", std::to_string(beat->first_weights_s()));

  ASSERT_TRUE(watcher_->wait_status(
      [](const Status& s) {
        return s.actors_lost() == 0 && s.actors_alive() == 2 && s.actor_restarts() == 1;
      },
      kWait))
      << logs();
  EXPECT_EQ(watcher_->actor(1)->restarts(), 1u);
  EXPECT_EQ(watcher_->actor(1)->pid(), static_cast<uint32_t>(again.pid()));
  // Chunks of the restarted actor are trained on.
  const uint64_t sent = watcher_->actor(1)->chunks_sent();
  ASSERT_TRUE(watcher_->wait_status(
      [&](const Status& s) {
        for (const auto& a : s.actors())
          if (a.actor_id() == 1 && a.chunks_sent() > sent) return true;
        return false;
      },
      kWait));

  l.signal(SIGTERM);
  expect_clean_exit(l, "learner");
  expect_clean_exit(a0, "actor 0");
  expect_clean_exit(again, "restarted actor 1");
}

TEST_F(FaultTest, TrainRestartsAKilledActorAndCountsTheRestart) {
  // On the run's standard partition, where the watcher listens.
  ChildProcess train({kBin + "/graphprox", "train", "--config", config_, "--actors", "2",
                      "--run-dir", run_dir_, "--partition", "graphprox." + run_id_},
                     {env_, path("train.log")});
  std::map<uint32_t, uint32_t> pids;
  ASSERT_TRUE(watcher_->wait(
      [&] {
        for (const auto& [id, h] : watcher_->last_heartbeat)
          if (h.policy_version() > 0) pids[id] = h.pid();
        return pids.size() == 2 && watcher_->status && watcher_->status->updates() >= 2;
      },
      kWait))
      << slurp(path("train.log")) << slurp(run_dir_ + "/logs/learner.log");

  ASSERT_EQ(::kill(static_cast<pid_t>(pids[0]), SIGKILL), 0);
  const auto beat = watcher_->wait_heartbeat(
      [&](const Heartbeat& h) {
        return h.actor_id() == 0 && h.pid() != pids[0] && h.first_weights_s() > 0;
      },
      kWait);
  ASSERT_TRUE(beat) << slurp(path("train.log"));
  std::printf(
      "rejoin under graphprox train: new actor 0 (pid %u) had the weights %.3f s after "
      "it started\n",
      beat->pid(), beat->first_weights_s());
  ASSERT_TRUE(
      watcher_->wait_status([](const Status& s) { return s.actor_restarts() == 1; }, kWait));

  train.signal(SIGTERM);
  expect_clean_exit(train, "graphprox train");
  const std::string out = slurp(path("train.log"));
  EXPECT_NE(out.find("actor 0 ended (killed by signal 9"), std::string::npos) << out;
  EXPECT_NE(out.find("restarting (1 restarts)"), std::string::npos) << out;
  EXPECT_NE(out.find("actor restarts: 1"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(run_dir_ + "/policy.pt"));
  EXPECT_FALSE(checkpoints().empty());
}

TEST_F(FaultTest, KilledLearnerResumesAndTheActorsCarryOnWithoutARestart) {
  ChildProcess l = learner({"--checkpoint-period", "1"}, "learner.log");
  ChildProcess a0 = actor(0, "actor0.log");
  ChildProcess a1 = actor(1, "actor1.log");
  ASSERT_TRUE(watcher_->wait_status([](const Status& s) { return s.updates() >= 4; }, kWait))
      << logs();
  ASSERT_TRUE(watcher_->wait([&] { return checkpoints().size() >= 2; }, kWait));

  l.signal(SIGKILL);
  ASSERT_TRUE(l.wait_for(milliseconds(10000)));
  // A kill during a checkpoint's write leaves its temporary file; the newest
  // complete checkpoint is what a resume reads.
  std::vector<std::string> names = checkpoints();
  names.erase(std::remove_if(names.begin(), names.end(),
                             [](const std::string& n) { return !is_final_checkpoint(n); }),
              names.end());
  ASSERT_FALSE(names.empty());
  const Checkpoint newest = read_checkpoint(names.back());
  ASSERT_GT(newest.policy_version(), 0u);
  EXPECT_EQ(newest.trainer_rng_size(), 4);
  EXPECT_FALSE(newest.torch_rng().empty());

  // The actors keep their weights and wait; nobody restarts them.
  std::map<uint32_t, uint64_t> held;
  ASSERT_TRUE(watcher_->wait(
      [&] {
        for (const auto& [id, h] : watcher_->last_heartbeat) held[id] = h.policy_version();
        return held.size() == 2;
      },
      kWait));
  std::this_thread::sleep_for(milliseconds(2000));
  ASSERT_TRUE(a0.running() && a1.running()) << logs();
  for (const auto& [id, v] : held) EXPECT_GT(v, 0u) << "actor " << id << " lost its weights";

  watcher_->status.reset();
  ChildProcess resumed = learner({"--resume", "--checkpoint-period", "1"}, "learner-resumed.log");
  ASSERT_TRUE(watcher_->wait_status([](const Status&) { return true; }, kWait)) << logs();
  const Status first = *watcher_->status;
  EXPECT_GE(first.policy_version(), newest.policy_version());
  EXPECT_GE(first.updates(), newest.updates());
  EXPECT_GE(first.env_steps(), newest.env_steps());
  EXPECT_GE(first.chunks_received(), newest.chunks_received());
  EXPECT_GE(first.episodes(), newest.episodes());
  EXPECT_NE(slurp(path("learner-resumed.log"))
                .find("resumed from " + run_dir_ + "/checkpoints/" + names.back() + ": version " +
                      std::to_string(newest.policy_version())),
            std::string::npos)
      << slurp(path("learner-resumed.log"));

  // Both actors (the same processes) train with the resumed learner.
  const auto t0 = std::chrono::steady_clock::now();
  for (uint32_t id : {0u, 1u}) {
    const auto beat = watcher_->wait_heartbeat(
        [&](const Heartbeat& h) {
          return h.actor_id() == id && h.policy_version() > newest.policy_version() + 1;
        },
        kWait);
    ASSERT_TRUE(beat) << logs();
    EXPECT_EQ(beat->pid(), static_cast<uint32_t>(id == 0 ? a0.pid() : a1.pid()));
  }
  std::printf(
      "resume: both actors on the resumed learner's new versions %.1f s after it "
      "published its first status\n",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  ASSERT_TRUE(watcher_->wait_status(
      [&](const Status& s) { return s.updates() >= newest.updates() + 4; }, kWait));

  resumed.signal(SIGTERM);
  expect_clean_exit(resumed, "resumed learner");
  expect_clean_exit(a0, "actor 0");
  expect_clean_exit(a1, "actor 1");
}

TEST_F(FaultTest, CrashInTheMiddleOfACheckpointWriteResumesFromTheLastCompleteOne) {
  // The third checkpoint write SIGKILLs the learner halfway through.
  ChildProcess l = learner({"--checkpoint-period", "0.5"}, "learner.log",
                           {"GRAPHPROX_KILL_DURING_WRITE=/checkpoints/checkpoint-#3"});
  ChildProcess a0 = actor(0, "actor0.log");
  const auto end = l.wait_for(milliseconds(static_cast<int>(kWait * 1000)));
  ASSERT_TRUE(end) << logs();
  ASSERT_FALSE(end->exited) << end->describe();
  EXPECT_EQ(end->signal, SIGKILL);

  std::vector<std::string> finals, partial;
  for (const std::string& n : checkpoints())
    (is_final_checkpoint(n) ? finals : partial).push_back(n);
  ASSERT_EQ(finals.size(), 2u) << logs();
  ASSERT_EQ(partial.size(), 1u);  // the half-written temporary file
  const Checkpoint last_good = read_checkpoint(finals.back());

  ChildProcess resumed = learner({"--resume"}, "learner-resumed.log");
  ASSERT_TRUE(watcher_->wait_status(
      [&](const Status& s) { return s.updates() >= last_good.updates() + 2; }, kWait))
      << logs();
  const std::string log = slurp(path("learner-resumed.log"));
  EXPECT_NE(log.find("resumed from " + run_dir_ + "/checkpoints/" + finals.back()),
            std::string::npos)
      << log;
  EXPECT_FALSE(fs::exists(run_dir_ + "/checkpoints/" + partial.front()))
      << "the partial write is cleared away on start";

  resumed.signal(SIGTERM);
  expect_clean_exit(resumed, "resumed learner");
  expect_clean_exit(a0, "actor 0");
}

}  // namespace
}  // namespace gp
