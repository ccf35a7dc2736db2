// Distributed training end to end: real graphprox-learner and graphprox-actor
// processes over real DDS on loopback (a domain and a run id of their own per
// test), started by `graphprox train` or directly. Budgets are environment
// steps, never seconds; the timeouts only bound a hung run.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dds_run_fixture.h"
#include "json_reader.h"
#include "run_command.h"
#include "svg_summary.h"
#include "test_support.h"
#include "util/child_process.h"

namespace gp {
namespace {

using gp::test::slurp;

namespace fs = std::filesystem;
using std::chrono::milliseconds;

const std::string kScript = std::string(GRAPHPROX_SOURCE_DIR) + "/deploy/python/load_policy.py";
using test::kBin;
using test::lines_of;

using TrainingTest = test::DdsRunTest;

TEST_F(TrainingTest, TrainRunsToItsBudgetAndExportsAPolicy) {
  const std::string run_dir = path("run");
  const auto [end, out] = run({kBin + "/graphprox", "train", "--config", config(768), "--actors",
                               "2", "--run-dir", run_dir, "--checkpoint-period", "1"});
  ASSERT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  EXPECT_NE(out.find("policy: "), std::string::npos) << out;

  // Status lines in the metrics log, the last one finished past the budget.
  const std::vector<std::string> lines = lines_of(slurp(run_dir + "/metrics.jsonl"));
  ASSERT_FALSE(lines.empty());
  const test::Json last = test::parse_json(lines.back());
  EXPECT_EQ(last["run_id"].string, run_id_);
  EXPECT_EQ(last["phase"].string, "finished");
  EXPECT_GE(last["env_steps"].number, 768);
  EXPECT_GE(last["policy_version"].number, 1);
  EXPECT_GT(last["chunks_trained"].number, 0);
  EXPECT_GT(last["episodes"].number, 0);

  // Checkpoints (at most the 3 kept) and the exported policy, checked in Python.
  int checkpoints = 0;
  for (const auto& e : fs::directory_iterator(run_dir + "/checkpoints")) {
    EXPECT_EQ(e.path().extension(), ".pb") << e.path();
    ++checkpoints;
  }
  EXPECT_GE(checkpoints, 1);
  EXPECT_LE(checkpoints, 3);
  const test::RunResult check =
      test::run_command({"/usr/bin/python3", kScript, run_dir + "/policy.pt", "--check"});
  EXPECT_EQ(check.status, 0) << check.output;

  // Resume continues the version count from the newest checkpoint.
  const auto [end2, out2] = run({kBin + "/graphprox", "train", "--config", config(1536), "--actors",
                                 "1", "--run-dir", run_dir, "--resume"});
  ASSERT_TRUE(end2.exited && end2.status == 0) << end2.describe() << "\n" << out2;
  const test::Json resumed = test::parse_json(lines_of(slurp(run_dir + "/metrics.jsonl")).back());
  EXPECT_GT(resumed["policy_version"].number, last["policy_version"].number);
  EXPECT_GE(resumed["env_steps"].number, 1536);
  EXPECT_GT(resumed["episodes"].number, last["episodes"].number);  // the count continues
  EXPECT_NE(slurp(run_dir + "/logs/learner.log").find("resumed from"), std::string::npos);

  // The run dir keeps the latest config and the earlier one, and a summary.
  EXPECT_EQ(slurp(run_dir + "/config.textproto"), slurp(config(1536)));
  EXPECT_EQ(slurp(run_dir + "/config.textproto.previous"), slurp(config(768)));
  const test::Json summary = test::parse_json(slurp(run_dir + "/summary.json"));
  EXPECT_EQ(summary["end"].string, "env-step budget reached");
  EXPECT_EQ(summary["env_steps"].number, resumed["env_steps"].number);
  EXPECT_EQ(summary["robot_transitions"].number, 4 * summary["env_steps"].number);
  EXPECT_GT(summary["wall_s"].number, 0.0);

  // Packaged, evaluated and reported as the results page does it.
  const std::string pkg = path("pkg");
  const auto [pe, po] = run(
      {kBin + "/graphprox", "package", "--run-dir", run_dir, "--out", pkg, "--curve-points", "5"});
  ASSERT_TRUE(pe.exited && pe.status == 0) << po;
  const std::vector<std::string> curve = lines_of(slurp(pkg + "/curve.jsonl"));
  ASSERT_GE(curve.size(), 2u);
  EXPECT_LE(curve.size(), 5u);
  EXPECT_EQ(test::parse_json(curve.back())["env_steps"].number, resumed["env_steps"].number);
  const std::string eval_json = path("eval.json");
  const auto [ee, eo] = run({kBin + "/graphprox", "eval", "--method", "random,graphprox",
                             "--policy", pkg + "/policy.pt", "--config", pkg + "/config.textproto",
                             "--episodes", "2", "--json", eval_json});
  ASSERT_TRUE(ee.exited && ee.status == 0) << eo;
  // The planners evaluated apart, on the same tasks, merge into one table.
  const std::string planners_json = path("planners.json"), other_json = path("other.json");
  for (const auto& [file, episodes] : {std::pair{planners_json, "2"}, std::pair{other_json, "3"}}) {
    const auto [pe2, po2] =
        run({kBin + "/graphprox", "eval", "--method", "pibt", "--config", pkg + "/config.textproto",
             "--episodes", episodes, "--json", file});
    ASSERT_TRUE(pe2.exited && pe2.status == 0) << po2;
  }
  const std::string page = path("RESULTS.md");
  const auto [re, ro] =
      run({kBin + "/graphprox", "report", "--section", "Small=" + eval_json + "," + planners_json,
           "--policy", "graphprox=" + pkg, "--out", page});
  ASSERT_TRUE(re.exited && re.status == 0) << ro;
  const std::string results = slurp(page);
  EXPECT_NE(results.find("| graphprox | "), std::string::npos) << results;
  EXPECT_NE(results.find("| random | "), std::string::npos) << results;
  EXPECT_NE(results.find("## Training"), std::string::npos) << results;
  EXPECT_NE(results.find("env-step budget reached"), std::string::npos) << results;
  EXPECT_NE(results.find("| pibt | "), std::string::npos) << results;
  // The same methods twice in one section: refused, unless one file is labelled.
  const auto [de, dout] = run({kBin + "/graphprox", "report", "--section",
                               "Small=" + eval_json + "," + eval_json, "--out", path("d.md")});
  EXPECT_TRUE(de.exited && de.status == 2) << dout;
  EXPECT_NE(dout.find("method graphprox is also in"), std::string::npos) << dout;
  const auto [le, lo] =
      run({kBin + "/graphprox", "report", "--section",
           "Small=" + eval_json + "," + eval_json + "#again", "--out", path("l.md")});
  ASSERT_TRUE(le.exited && le.status == 0) << lo;
  EXPECT_NE(slurp(path("l.md")).find("| graphprox (again) | "), std::string::npos);
  const auto [me, mo] = run({kBin + "/graphprox", "report", "--section",
                             "Small=" + eval_json + "," + other_json, "--out", path("z.md")});
  EXPECT_TRUE(me.exited && me.status == 2) << mo;
  EXPECT_NE(mo.find("tasks.episodes differs"), std::string::npos) << mo;

  // Bad input: a dir that is not a finished run; a file that is not an eval.
  const auto [be, bo] = run({kBin + "/graphprox", "package", "--run-dir", pkg, "--out", path("x")});
  EXPECT_TRUE(be.exited && be.status == 2) << bo;
  EXPECT_NE(bo.find("metrics.jsonl"), std::string::npos) << bo;
  const auto [ne, no] = run({kBin + "/graphprox", "report", "--section",
                             "S=" + run_dir + "/summary.json", "--out", path("y.md")});
  EXPECT_TRUE(ne.exited && ne.status == 2) << no;
  EXPECT_NE(no.find("not a graphprox eval file"), std::string::npos) << no;
  EXPECT_FALSE(fs::exists(path("y.md")));

  // A fresh run into the same dir would mix its checkpoints with these: refused.
  const auto [end3, out3] =
      run({kBin + "/graphprox-learner", "--config", config(768), "--run-dir", run_dir});
  EXPECT_TRUE(end3.exited && end3.status == 2) << end3.describe() << out3;
  EXPECT_NE(out3.find("--resume"), std::string::npos) << out3;
}

// Imitation on training floors through real processes over DDS: two actors
// draw a new floor per episode and label it with PIBT, the learner rebuilds
// every floor from its chunks (none dropped) and its cross-entropy moves the
// policy towards the expert within the env-step budget.
TEST_F(TrainingTest, ImitationOnTrainingFloorsOverDds) {
  const std::string run_dir = path("floors-run");
  const std::string cfg = write(
      "floors.textproto",
      small_config_text("batch_chunks: 4 epochs: 4 minibatches: 2 learning_rate: 0.003 "
                        "env_step_budget: 2400",
                        "imitation { expert: \"pibt\" expert_episodes: 0.5 }\n"
                        "floors { min_size: 10 max_size: 16 min_density: 0.03 max_density: 0.12\n"
                        "         max_robots: 12 }\n"));
  const auto [end, out] =
      run({kBin + "/graphprox", "train", "--config", cfg, "--actors", "2", "--run-dir", run_dir});
  ASSERT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  const std::vector<std::string> lines = lines_of(slurp(run_dir + "/metrics.jsonl"));
  ASSERT_FALSE(lines.empty());
  const test::Json last = test::parse_json(lines.back());
  EXPECT_EQ(last["phase"].string, "finished");
  EXPECT_GE(last["env_steps"].number, 2400);
  EXPECT_GT(last["episodes"].number, 0);
  // The robots per episode varied: the summary gives no robot-transition product.
  const test::Json summary = test::parse_json(slurp(run_dir + "/summary.json"));
  EXPECT_FALSE(summary.has("robot_transitions"));
  EXPECT_EQ(summary["env_steps"].number, last["env_steps"].number);
  // An untrained policy is near uniform over the legal moves: its
  // cross-entropy is about log 3 = 1.1 or more, and its argmax agrees with
  // PIBT on about a third of the robots. Trained, far less and on most,
  // averaged over the updates: one update's figures depend on the floors of
  // its batch (0.58 to 0.86 agreement from run to run), their mean far less.
  double loss = 0, agreement = 0;
  int updates = 0;
  for (const std::string& line : lines) {
    const test::Json m = test::parse_json(line);
    if (!m.has("imitation_loss") || !(m["imitation_loss"].number > 0.0)) continue;
    loss += m["imitation_loss"].number;
    agreement += m["expert_agreement"].number;
    ++updates;
  }
  ASSERT_GE(updates, 2);
  EXPECT_LT(loss / updates, 0.95);
  EXPECT_GT(agreement / updates, 0.6);
  // Every chunk's floor was rebuilt and accepted: no chunk refused, only
  // stale ones or those queued when the run ended.
  for (const auto& [reason, count] :
       last.has("dropped") ? last["dropped"].object : std::map<std::string, test::Json>{}) {
    EXPECT_TRUE(reason == "stale" || reason == "at_shutdown" || count.number == 0)
        << reason << ": " << count.number;
  }
}

// A new run from the committed 40x40 GraphProx policy, on another floor and
// with parked-robot routing (the network is the same; the features differ).
TEST_F(TrainingTest, InitPolicyStartsANewRunFromAPolicysWeights) {
  const std::string policy =
      std::string(GRAPHPROX_SOURCE_DIR) + "/policies/warehouse40-30-graphprox/policy.pt";
  const std::string model =
      "model { graphprox {} features { direction_channels: true route_around_parked: true } }\n";
  const std::string cfg = write("init.textproto", slurp(config(256)) + model);
  const std::string run_dir = path("run");
  const auto [end, out] = run({kBin + "/graphprox", "train", "--config", cfg, "--actors", "1",
                               "--run-dir", run_dir, "--init-policy", policy});
  ASSERT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  EXPECT_NE(slurp(run_dir + "/logs/learner.log").find("initial weights from"), std::string::npos);
  const test::Json summary = test::parse_json(slurp(run_dir + "/summary.json"));
  const test::Json base = test::parse_json(
      slurp(std::string(GRAPHPROX_SOURCE_DIR) + "/policies/warehouse40-30-graphprox/summary.json"));
  EXPECT_EQ(summary["init_policy"]["path"].string, policy);
  EXPECT_EQ(summary["init_policy"]["version"].number, base["policy_version"].number);
  EXPECT_EQ(summary["init_policy"]["env_steps"].number, base["env_steps"].number);
  // The trained weights, not a fresh network: its episodes succeed from the
  // start (a fresh network's reached 12.5% of the goals in this budget).
  const std::string last_line = lines_of(slurp(run_dir + "/metrics.jsonl")).back();
  const test::Json last = test::parse_json(last_line);
  EXPECT_GE(last["episodes"].number, 4) << last_line;
  EXPECT_GE(last["success_rate"].number, 80.0) << last_line;
  // The results page counts both stages' training.
  const std::string pkg = path("pkg"), page = path("RESULTS.md");
  const auto [pe, po] = run({kBin + "/graphprox", "package", "--run-dir", run_dir, "--out", pkg});
  ASSERT_TRUE(pe.exited && pe.status == 0) << po;
  const std::string eval_json = path("eval.json");
  const auto [ee, eo] =
      run({kBin + "/graphprox", "eval", "--method", "graphprox", "--policy", pkg + "/policy.pt",
           "--config", pkg + "/config.textproto", "--episodes", "1", "--json", eval_json});
  ASSERT_TRUE(ee.exited && ee.status == 0) << eo;
  const auto [re, ro] = run({kBin + "/graphprox", "report", "--section", "S=" + eval_json,
                             "--policy", "graphprox=" + pkg, "--out", page});
  ASSERT_TRUE(re.exited && re.status == 0) << ro;
  const std::string results = slurp(page);
  EXPECT_NE(results.find("started from `" + policy + "` (version " +
                         std::to_string(static_cast<long long>(base["policy_version"].number))),
            std::string::npos)
      << results;
  // The base policy is a first stage: its folder's summary names no earlier one.
  const long long all_steps =
      static_cast<long long>(summary["env_steps"].number + base["env_steps"].number);
  EXPECT_NE(
      results.find("in all, over 2 stages, " + std::to_string(all_steps) + " environment steps"),
      std::string::npos)
      << results;

  // A network the config does not describe, and --resume with it, are refused.
  const std::string other =
      write("other.textproto", slurp(config(256)) + "model { graphprox { layers: 1 } }\n");
  const auto [e2, o2] = run({kBin + "/graphprox-learner", "--config", other, "--run-dir",
                             path("run2"), "--init-policy", policy});
  EXPECT_TRUE(e2.exited && e2.status == 2) << e2.describe() << o2;
  EXPECT_NE(o2.find("does not fit the config's network"), std::string::npos) << o2;
  const auto [e3, o3] = run({kBin + "/graphprox-learner", "--config", cfg, "--run-dir",
                             path("run3"), "--init-policy", policy, "--resume"});
  EXPECT_TRUE(e3.exited && e3.status == 2) << e3.describe() << o3;
  EXPECT_NE(o3.find("--init-policy"), std::string::npos) << o3;
}

TEST_F(TrainingTest, MonitorSeesALateActorAndSigtermFinishesCleanly) {
  const std::string cfg = config(1000000);
  const std::string run_dir = path("run");
  ChildProcess learner({kBin + "/graphprox-learner", "--config", cfg, "--run-dir", run_dir},
                       {env_, path("learner.log")});
  // Before any actor: a status in "starting" or "waiting", naming the learner.
  auto [m0, first] =
      run({kBin + "/graphprox", "monitor", "--config", cfg, "--once", "--json", "--timeout", "60"});
  ASSERT_TRUE(m0.exited && m0.status == 0) << first << slurp(path("learner.log"));
  const test::Json s0 = test::parse_json(lines_of(first).back());
  EXPECT_TRUE(s0["phase"].string == "waiting" || s0["phase"].string == "starting")
      << s0["phase"].string;
  EXPECT_EQ(s0["learner"]["pid"].number, learner.pid());

  ChildProcess actor({kBin + "/graphprox-actor", "--config", cfg, "--actor-id", "7"},
                     {env_, path("actor.log")});
  // The actor gets the weights (transient-local) and training starts.
  bool trained = false;
  for (int i = 0; i < 120 && !trained; ++i) {
    auto [m, out] = run({kBin + "/graphprox", "monitor", "--config", cfg, "--once", "--json"});
    ASSERT_TRUE(m.exited && m.status == 0) << out;
    const test::Json s = test::parse_json(lines_of(out).back());
    trained = s["updates"].number >= 2 && s["actors_alive"].number >= 1;
  }
  ASSERT_TRUE(trained) << slurp(path("learner.log")) << slurp(path("actor.log"));

  learner.signal(SIGTERM);
  const auto le = learner.wait_for(milliseconds(60000));
  ASSERT_TRUE(le) << slurp(path("learner.log"));
  EXPECT_TRUE(le->exited && le->status == 0) << le->describe() << slurp(path("learner.log"));
  EXPECT_TRUE(fs::exists(run_dir + "/policy.pt"));
  // STOP reaches the actor, which exits 0.
  const auto ae = actor.wait_for(milliseconds(30000));
  ASSERT_TRUE(ae) << slurp(path("actor.log"));
  EXPECT_TRUE(ae->exited && ae->status == 0) << ae->describe();
  EXPECT_NE(slurp(path("actor.log")).find("stop from the learner"), std::string::npos)
      << slurp(path("actor.log"));
}

// A fresh run as a user watches it: the monitor's dashboard redrawn in place
// on a terminal (script(1) gives it one), plain lines when piped, then the
// run's learning curves plotted and an episode of its policy rendered.
TEST_F(TrainingTest, FreshRunIsWatchedLiveThenPlottedAndRendered) {
  const std::string cfg = config(1024);
  const std::string run_dir = path("run");
  // Started before the run: they wait for the run folder to say where the run is.
  const std::string monitor = kBin + "/graphprox monitor --run-dir " + test::shell_quote(run_dir);
  ChildProcess live({"script", "-qefc", monitor, "/dev/null"}, {env_, path("live.log")});
  ChildProcess plain({kBin + "/graphprox", "monitor", "--run-dir", run_dir},
                     {env_, path("plain.log")});
  const auto [end, out] =
      run({kBin + "/graphprox", "train", "--config", cfg, "--actors", "1", "--run-dir", run_dir});
  ASSERT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  for (ChildProcess* m : {&live, &plain}) {
    const auto e = m->wait_for(milliseconds(60000));
    const ChildExit me = e ? *e : m->stop(milliseconds(2000));
    EXPECT_TRUE(me.exited && me.status == 0) << me.describe();
  }
  const std::string screen = slurp(path("live.log"));
  EXPECT_NE(screen.find("GraphProx run " + run_id_), std::string::npos) << screen;
  EXPECT_NE(screen.find("progress  ["), std::string::npos) << screen;
  EXPECT_NE(screen.find("ETA"), std::string::npos) << screen;
  EXPECT_NE(screen.find("\x1b[J"), std::string::npos) << "never redrawn in place:\n" << screen;
  EXPECT_NE(screen.find("· finished ·"), std::string::npos) << screen;
  const std::string lines = slurp(path("plain.log"));
  EXPECT_EQ(lines.find('\x1b'), std::string::npos) << lines;
  EXPECT_NE(lines.find("finished"), std::string::npos) << lines;

  const std::string plot = path("curves.svg");
  const auto [pe, po] = run({kBin + "/graphprox", "plot", run_dir, "--out", plot});
  ASSERT_TRUE(pe.exited && pe.status == 0) << po;
  EXPECT_EQ(test::svg_summary(plot)["root"].string, "{http://www.w3.org/2000/svg}svg");

  const std::string episode = path("episode.svg");
  const auto [re, ro] = run({kBin + "/graphprox", "render", "--method", "graphprox", "--policy",
                             run_dir + "/policy.pt", "--config", cfg, "--out", episode});
  ASSERT_TRUE(re.exited && re.status == 0) << ro;
  const test::Json svg = test::svg_summary(episode);
  EXPECT_EQ(svg["moving_robots"].number, 4);
  EXPECT_TRUE(svg["animation_problems"].array.empty());
}

TEST_F(TrainingTest, BadConfigFailsBeforeStartingAnything) {
  const std::string bad = write("bad.textproto", "robots: 0\n");
  const auto [end, out] = run({kBin + "/graphprox", "train", "--config", bad});
  EXPECT_TRUE(end.exited && end.status == 2) << end.describe() << out;
  EXPECT_NE(out.find("bad.textproto"), std::string::npos) << out;
  const auto [le, lout] =
      run({kBin + "/graphprox-learner", "--config", bad, "--run-dir", path("r")});
  EXPECT_TRUE(le.exited && le.status == 2) << lout;
  const auto [ae, aout] = run({kBin + "/graphprox-actor", "--config", bad, "--actor-id", "0"});
  EXPECT_TRUE(ae.exited && ae.status == 2) << aout;
}

}  // namespace
}  // namespace gp
