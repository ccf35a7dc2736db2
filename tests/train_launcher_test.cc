// `graphprox train` as people use it from a terminal: Ctrl-C reaches the
// whole foreground process group, two terminals run the same config at once,
// a run folder is reused by mistake, the learner starts with no actors. Real
// processes over real DDS on loopback; budgets are environment steps, the
// timeouts only bound a hung run.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "dds_run_fixture.h"
#include "json_reader.h"
#include "test_support.h"
#include "util/child_process.h"

namespace gp {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;
using test::kBin;
using test::slurp;

class TrainLauncherTest : public test::DdsRunTest {
 protected:
  // `graphprox train` leading a process group of its own, as a shell's job is.
  ChildProcess start_train(const std::vector<std::string>& extra, const std::string& log) {
    std::vector<std::string> argv = {kBin + "/graphprox", "train"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    ChildOptions o{env_, path(log)};
    o.own_process_group = true;
    return ChildProcess(argv, o);
  }

  // Waits until the run's metrics.jsonl shows an update (bounded).
  bool wait_for_training(const std::string& run_dir, ChildProcess& train) {
    for (int i = 0; i < 1200; ++i) {
      if (std::regex_search(slurp(run_dir + "/metrics.jsonl"), std::regex("\"updates\":[1-9]")))
        return true;
      if (!train.running()) return false;
      usleep(100000);
    }
    return false;
  }

  ChildExit finish(ChildProcess& p, milliseconds limit = milliseconds(240000)) {
    auto e = p.wait_for(limit);
    if (!e) ADD_FAILURE() << "did not finish in time";
    return e ? *e : p.stop(milliseconds(2000));
  }

  static int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  }
};

// The newest whole status line of a run's metrics.jsonl (a live learner may
// be halfway through writing the last one); an empty object before any.
test::Json last_status(const std::string& run_dir) {
  const std::string text = slurp(run_dir + "/metrics.jsonl");
  std::vector<std::string> rows = test::lines_of(text);
  if (!rows.empty() && text.back() != '\n') rows.pop_back();
  return test::parse_json(rows.empty() ? "{}" : rows.back());
}

bool has_checkpoint(const std::string& run_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(run_dir) / "checkpoints", ec))
    if (e.path().filename().string().rfind("checkpoint-", 0) == 0) return true;
  return false;
}

// A terminal's Ctrl-C: SIGINT to train's whole process group. The learner
// is told once, finishes, and leaves its final checkpoint and policy.
TEST_F(TrainLauncherTest, CtrlCToTheWholeProcessGroupFinishesTheRunCleanly) {
  const std::string run_dir = path("run");
  ChildProcess train = start_train(
      {"--config", config(10000000), "--actors", "2", "--run-dir", run_dir}, "train.log");
  ASSERT_TRUE(wait_for_training(run_dir, train)) << slurp(path("train.log"));
  ASSERT_EQ(::kill(-train.pid(), SIGINT), 0);
  const ChildExit end = finish(train);
  const std::string out = slurp(path("train.log"));
  const std::string learner_log = slurp(run_dir + "/logs/learner.log");
  EXPECT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out << learner_log;
  EXPECT_NE(out.find("learner: exit status 0"), std::string::npos) << out;
  EXPECT_EQ(out.find("killed by signal"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(run_dir + "/policy.pt"));
  EXPECT_TRUE(has_checkpoint(run_dir));
  const test::Json summary = test::parse_json(slurp(run_dir + "/summary.json"));
  EXPECT_EQ(summary["end"].string, "signal 15");  // the launcher's SIGTERM, once
  EXPECT_GE(summary["updates"].number, 1);
}

// Learner ranks: `train --learners 2` on the quickstart config reaches the
// success one learner reaches within the same env-step budget, its status
// lists both ranks, and every chunk either rank received is trained or
// counted as dropped, and the policy lag of every trained chunk is counted.
TEST_F(TrainLauncherTest, TwoLearnerRanksLearnTheQuickstartAsOneLearnerDoes) {
  const std::string quickstart =
      std::string(GRAPHPROX_SOURCE_DIR) + "/configs/quickstart.textproto";
  std::map<int, test::Json> finals;
  for (const int learners : {1, 2}) {
    const std::string run_dir = path("run-" + std::to_string(learners));
    const std::string log = "train-" + std::to_string(learners) + ".log";
    ChildProcess train = start_train({"--config", quickstart, "--actors", "2", "--learners",
                                      std::to_string(learners), "--run-dir", run_dir},
                                     log);
    const ChildExit end = finish(train, milliseconds(600000));
    const std::string out = slurp(path(log));
    ASSERT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
    finals[learners] = test::parse_json(slurp(run_dir + "/summary.json"));
    const test::Json last = last_status(run_dir);
    EXPECT_EQ(last["phase"].string, "finished");
    // Every chunk trained or dropped as stale is in the lag counts, over every rank.
    double lagged = 0;
    for (const Json& n : last["lag_chunks"].array) lagged += n.number;
    const double stale = last["dropped"].has("stale") ? last["dropped"]["stale"].number : 0;
    EXPECT_EQ(lagged, last["chunks_trained"].number + stale);
    EXPECT_GT(last["lag_chunks"].array.front().number, 0) << "some chunks had no lag";
    if (learners == 2) {
      EXPECT_NE(out.find("| learners 2 |"), std::string::npos) << out;
      EXPECT_NE(out.find("learner rank 1: exit status 0"), std::string::npos) << out;
      const std::vector<Json>& ranks = last["ranks"].array;
      ASSERT_EQ(ranks.size(), 2u);
      double received = 0, trained = 0;
      for (size_t r = 0; r < 2; ++r) {
        EXPECT_EQ(ranks[r]["rank"].number, static_cast<double>(r));
        EXPECT_GT(ranks[r]["chunks_trained"].number, 0) << "each rank trains a share";
        received += ranks[r]["chunks_received"].number;
        trained += ranks[r]["chunks_trained"].number;
      }
      EXPECT_EQ(received, last["chunks_received"].number);
      EXPECT_EQ(trained, last["chunks_trained"].number);
      double dropped = 0;
      for (const auto& [reason, n] : last["dropped"].object) dropped += n.number;
      EXPECT_EQ(received, trained + dropped);
    } else {
      EXPECT_TRUE(!last.has("ranks") || last["ranks"].array.empty()) << "one learner lists none";
    }
  }
  const double one = finals[1]["rolling_success_rate"].number;
  const double two = finals[2]["rolling_success_rate"].number;
  std::printf(
      "quickstart rolling success: 1 rank %.1f%% at %.0f env steps, 2 ranks %.1f%% at %.0f\n", one,
      finals[1]["env_steps"].number, two, finals[2]["env_steps"].number);
  EXPECT_GE(one, 90.0);
  EXPECT_GE(two, one - 5.0);
  EXPECT_LE(finals[2]["env_steps"].number, finals[1]["env_steps"].number + 4096);
}

// Ctrl-C with learner ranks: every rank stops, rank 0 leaves its checkpoint
// and the policy.
TEST_F(TrainLauncherTest, CtrlCWithTwoLearnerRanksLeavesACheckpointAndThePolicy) {
  const std::string run_dir = path("run");
  ChildProcess train = start_train(
      {"--config", config(10000000), "--actors", "2", "--learners", "2", "--run-dir", run_dir},
      "train.log");
  ASSERT_TRUE(wait_for_training(run_dir, train)) << slurp(path("train.log"));
  ASSERT_EQ(::kill(-train.pid(), SIGINT), 0);
  const ChildExit end = finish(train);
  const std::string out = slurp(path("train.log"));
  EXPECT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  EXPECT_NE(out.find("learner: exit status 0"), std::string::npos) << out;
  EXPECT_NE(out.find("learner rank 1: exit status 0"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(run_dir + "/policy.pt"));
  EXPECT_TRUE(has_checkpoint(run_dir));
  EXPECT_NE(slurp(run_dir + "/logs/learner-1.log").find("learner rank 1 done"), std::string::npos);
}

// A lost rank (killed) fails the others' next collective: rank 0 ends the
// run with a checkpoint and the policy, and the run resumes with another
// world size.
TEST_F(TrainLauncherTest, ALostLearnerRankEndsTheRunWithACheckpointThatResumesWithOneRank) {
  const std::string run_dir = path("run");
  ChildProcess train = start_train(
      {"--config", config(10000000), "--actors", "2", "--learners", "2", "--run-dir", run_dir},
      "train.log");
  ASSERT_TRUE(wait_for_training(run_dir, train)) << slurp(path("train.log"));
  const test::Json status = last_status(run_dir);
  ASSERT_EQ(status["ranks"].array.size(), 2u);
  const auto rank1 = static_cast<pid_t>(status["ranks"].array[1]["pid"].number);
  ASSERT_EQ(::kill(rank1, SIGKILL), 0);
  const ChildExit end = finish(train);
  const std::string out = slurp(path("train.log"));
  EXPECT_TRUE(end.exited && end.status == 1) << end.describe() << "\n" << out;
  EXPECT_NE(out.find("learner rank 1: killed by signal 9"), std::string::npos) << out;
  EXPECT_NE(slurp(run_dir + "/logs/learner.log").find("training failed"), std::string::npos);
  EXPECT_TRUE(fs::exists(run_dir + "/policy.pt"));
  ASSERT_TRUE(has_checkpoint(run_dir));
  const test::Json summary = test::parse_json(slurp(run_dir + "/summary.json"));
  const double version = summary["policy_version"].number;
  const auto budget = static_cast<uint64_t>(summary["env_steps"].number) + 2048;

  const auto [end2, out2] =
      run({kBin + "/graphprox", "train", "--config", config(budget), "--actors", "1", "--learners",
           "1", "--run-dir", run_dir, "--resume"});
  ASSERT_TRUE(end2.exited && end2.status == 0) << end2.describe() << "\n" << out2;
  const test::Json resumed = test::parse_json(slurp(run_dir + "/summary.json"));
  EXPECT_GT(resumed["policy_version"].number, version);
  EXPECT_EQ(resumed["end"].string, "env-step budget reached");
}

// Two terminals, one config (one run id), two run folders: each run gets a
// partition of its own, so neither sees the other's actors or chunks.
TEST_F(TrainLauncherTest, TwoRunsWithTheSameRunIdOnOneHostTrainApart) {
  const std::string cfg = config(1536);
  ChildProcess a = start_train({"--config", cfg, "--actors", "2", "--run-dir", path("a")}, "a.log");
  ChildProcess b = start_train({"--config", cfg, "--actors", "2", "--run-dir", path("b")}, "b.log");
  const ChildExit ea = finish(a), eb = finish(b);
  ASSERT_TRUE(ea.exited && ea.status == 0) << slurp(path("a.log"));
  ASSERT_TRUE(eb.exited && eb.status == 0) << slurp(path("b.log"));
  std::set<std::string> partitions;
  for (const char* run : {"a", "b"}) {
    const std::string log = slurp(path(run) + "/logs/learner.log");
    EXPECT_EQ(count(log, " joined: "), 2) << log;  // its own two actors, nobody else's
    EXPECT_EQ(count(log, " is back as pid "), 0) << log;
    const test::Json dds = test::parse_json(slurp(path(run) + "/dds.json"));
    partitions.insert(dds["partition"].string);
    const test::Json last = last_status(path(run));
    EXPECT_EQ(last["actor_restarts"].number, 0);
    for (const char* reason : {"future", "queue_full", "map_hash", "model"})
      EXPECT_EQ(last["dropped"].object.count(reason), 0u) << run << ": " << reason;
  }
  EXPECT_EQ(partitions.size(), 2u);
}

// A second run forced onto the first one's partition is refused before it
// publishes anything, and the first trains on to its budget untouched.
TEST_F(TrainLauncherTest, ASecondLearnerOnTheSamePartitionIsRefused) {
  const std::string cfg = config(10000000);
  const std::string partition = "graphprox." + run_id_ + ".shared";
  ChildProcess first = start_train(
      {"--config", cfg, "--actors", "1", "--run-dir", path("first"), "--partition", partition},
      "first.log");
  ASSERT_TRUE(wait_for_training(path("first"), first)) << slurp(path("first.log"));

  const auto [second, out] = run({kBin + "/graphprox", "train", "--config", cfg, "--actors", "1",
                                  "--run-dir", path("second"), "--partition", partition});
  EXPECT_TRUE(second.exited && second.status == 2) << second.describe() << "\n" << out;
  EXPECT_NE(out.find("another learner already trains it"), std::string::npos) << out;
  EXPECT_NE(out.find("partition " + partition), std::string::npos) << out;
  EXPECT_EQ(out.find("learner ready"), std::string::npos) << out;  // no actor was started
  EXPECT_FALSE(fs::exists(path("second") + "/metrics.jsonl"));

  // A standalone learner on that partition is refused the same way.
  const auto [lone, lone_out] =
      run({"/usr/bin/env", "GRAPHPROX_DDS_PARTITION=" + partition, kBin + "/graphprox-learner",
           "--config", cfg, "--run-dir", path("lone")});
  EXPECT_TRUE(lone.exited && lone.status == 2) << lone.describe() << "\n" << lone_out;
  EXPECT_NE(lone_out.find("another learner already trains it"), std::string::npos) << lone_out;

  // The first run trained on, undisturbed, and still finishes cleanly.
  const auto chunks_received = [&] {
    const test::Json s = last_status(path("first"));
    return s.object.count("chunks_received") ? s["chunks_received"].number : 0.0;
  };
  const double chunks_before = chunks_received();
  for (int i = 0; i < 600 && chunks_received() <= chunks_before; ++i) usleep(100000);
  first.signal(SIGTERM);
  const ChildExit end = finish(first);
  EXPECT_TRUE(end.exited && end.status == 0) << slurp(path("first.log"));
  const std::string log = slurp(path("first") + "/logs/learner.log");
  EXPECT_EQ(count(log, " joined: "), 1) << log;  // its own actor, nobody else's
  EXPECT_EQ(count(log, " is back as pid "), 0) << log;
  EXPECT_EQ(count(log, "another learner"), 0) << log;
  const test::Json last = last_status(path("first"));
  EXPECT_EQ(last["phase"].string, "finished");
  EXPECT_GT(last["chunks_received"].number, chunks_before);
  EXPECT_EQ(last["actor_restarts"].number, 0);
  EXPECT_EQ(last["dropped"].object.count("future"), 0u);
}

// Reusing a finished run's folder: train says why the learner refused
// (not just its exit status) and starts no actor.
TEST_F(TrainLauncherTest, TrainShowsWhyTheLearnerRefusedAndStartsNoActor) {
  const std::string cfg = config(512), run_dir = path("run");
  const auto [first, out1] =
      run({kBin + "/graphprox", "train", "--config", cfg, "--actors", "1", "--run-dir", run_dir});
  ASSERT_TRUE(first.exited && first.status == 0) << out1;
  const auto [again, out] =
      run({kBin + "/graphprox", "train", "--config", cfg, "--actors", "1", "--run-dir", run_dir});
  EXPECT_TRUE(again.exited && again.status == 2) << again.describe() << "\n" << out;
  EXPECT_NE(out.find("holds checkpoints of an earlier run"), std::string::npos) << out;
  EXPECT_NE(out.find("--resume"), std::string::npos) << out;
  EXPECT_EQ(out.find("learner ready"), std::string::npos) << out;
}

// A learner nobody sends chunks to says what it waits for, and at its end
// writes no untrained policy and exits non-zero.
TEST_F(TrainLauncherTest, ALearnerWithoutActorsSaysSoAndExportsNothing) {
  const std::string run_dir = path("run");
  const auto [end, out] = run({kBin + "/graphprox-learner", "--config", config(4096), "--run-dir",
                               run_dir, "--max-wall", "11"});
  EXPECT_TRUE(end.exited && end.status == 1) << end.describe() << "\n" << out;
  EXPECT_NE(out.find("waiting for actors"), std::string::npos) << out;
  EXPECT_NE(out.find("no policy written"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(run_dir + "/policy.pt"));
  EXPECT_FALSE(has_checkpoint(run_dir));
}

// An actor with no learner says what it waits for.
TEST_F(TrainLauncherTest, AnActorWithoutALearnerSaysWhatItWaitsFor) {
  const auto [end, out] = run(
      {kBin + "/graphprox-actor", "--config", config(4096), "--actor-id", "0", "--max-wall", "6"});
  EXPECT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  EXPECT_NE(out.find("waiting for the learner's first weights"), std::string::npos) << out;
  EXPECT_NE(out.find("partition graphprox." + run_id_), std::string::npos) << out;
}

}  // namespace
}  // namespace gp
