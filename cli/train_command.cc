// graphprox train: the main job on one host. Starts graphprox-learner (next
// to this binary), waits until it holds the run, then N graphprox-actor
// processes; shows the learner's status as it arrives, restarts actors that
// crash, and on Ctrl-C/SIGTERM asks the learner to finish (final checkpoint
// and export; it then tells the actors to stop) so every process exits
// cleanly. A second Ctrl-C aborts: every process is killed.
//
// The children lead process groups of their own, so a terminal's Ctrl-C
// (sent to the whole foreground group) reaches only this launcher, which
// tells the learner once. Each run folder gets a DDS partition of its own
// unless --partition says otherwise, so two runs with the same run id on one
// host never train on each other's data.
//
// --learners W starts W learner ranks (graphprox-learner --rank R
// --world-size W --rendezvous 127.0.0.1:<free port>); rank 0 is the learner
// above (logs/learner.log), rank R logs to logs/learner-R.log. A stop goes to
// every rank; the run's exit status is rank 0's.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "config/run_config.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "util/child_process.h"
#include "util/free_port.h"
#include "util/input_error.h"
#include "util/machine.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

struct TrainArgs {
  std::string config, run_dir, partition;
  int actors = 2;
  int learners = 1;
  bool resume = false;
  std::string init_policy;
  double checkpoint_period_s = 60.0;
  double target_success = 0.0;
  double max_wall_s = 0.0;
  int max_restarts = 10;
};

std::string progress_line(const graphprox::proto::Status& s) {
  const double budget = static_cast<double>(s.env_step_budget());
  const double steps = static_cast<double>(s.env_steps());
  std::string progress;
  if (budget > 0) {
    char buf[64];
    const double done = std::min(1.0, steps / budget);
    // ETA from the average rate so far; the learner's rate is steady once warm.
    const double eta = steps > 0 ? s.wall_s() * (budget - steps) / steps : 0.0;
    std::snprintf(buf, sizeof buf, " %3.0f%% ETA %4.0fs", 100.0 * done, std::max(0.0, eta));
    progress = buf;
  }
  std::string lost;
  if (s.actors_lost() > 0) lost = " (" + std::to_string(s.actors_lost()) + " lost)";
  if (s.ranks_size() > 1) lost += " | learners " + std::to_string(s.ranks_size());
  // Lifelong runs: goals per step beside the success rate.
  char goals[40] = "";
  if (s.throughput() > 0) std::snprintf(goals, sizeof goals, " %.3f goals/step", s.throughput());
  char line[400];
  std::snprintf(line, sizeof line,
                "[%6.0fs] v%-5llu steps %-9llu%s | success %5.1f%%%s return %7.3f (%llu episodes)"
                " | %6.0f samples/s | actors %u%s | %s",
                s.wall_s(), static_cast<unsigned long long>(s.policy_version()),
                static_cast<unsigned long long>(s.env_steps()), progress.c_str(), s.success_rate(),
                goals, s.episode_return(), static_cast<unsigned long long>(s.episodes()),
                s.samples_per_s(), s.actors_alive(), lost.c_str(),
                graphprox::proto::LearnerPhase_Name(s.phase()).c_str());
  return line;
}

// The partition of a run folder on this host: the run's own name plus a
// hash of the host and the folder's absolute path (FNV-1a), so two runs of
// one config on one host (two terminals, two users) stay apart, while a
// resumed run keeps its partition.
std::string run_folder_partition(const std::string& run_id, const fs::path& run_dir) {
  std::error_code ec;
  fs::path where = fs::weakly_canonical(fs::absolute(run_dir), ec);
  if (ec) where = fs::absolute(run_dir).lexically_normal();
  const std::string key = host_name() + ":" + where.string();
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : key) h = (h ^ c) * 1099511628211ull;
  char tail[17];
  std::snprintf(tail, sizeof tail, "%08llx", static_cast<unsigned long long>(h & 0xffffffffu));
  return transport::default_partition(run_id) + "." + tail;
}

// The last line of a log that says what went wrong ("error: ...", an
// [error] log line, or "internal error: ..."); empty when there is none.
std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, found;
  while (std::getline(in, line)) {
    if (line.rfind("error: ", 0) == 0 || line.rfind("internal error: ", 0) == 0 ||
        line.find("[error] ") != std::string::npos)
      found = line;
  }
  return found;
}

// Says how the learner ended and, when it failed, why (its log's last error).
void report_learner_end(const std::string& who, const ChildExit& e, const fs::path& log) {
  std::cout << who << ": " << e.describe();
  if (!(e.exited && e.status == 0)) {
    const std::string why = last_error_line(log);
    if (!why.empty()) std::cout << "\n  " << why;
    std::cout << "\n  (the whole log: " << log.string() << ")";
  }
  std::cout << std::endl;
}

int run_train(const TrainArgs& a) {
  RunSetup setup = load_training_config(a.config);  // bad configs fail here, before any process
  transport::apply_environment_overrides(setup.transport);
  const std::string run_dir = a.run_dir.empty() ? "runs/" + setup.run_id : a.run_dir;
  std::error_code ec;
  fs::create_directories(fs::path(run_dir) / "logs", ec);
  if (ec) throw InputError(run_dir, 0, "cannot create the run dir: " + ec.message());
  if (!a.partition.empty()) {
    setup.transport.partition = a.partition;  // --partition, then GRAPHPROX_DDS_PARTITION
  } else if (setup.transport.partition.empty()) {
    setup.transport.partition = run_folder_partition(setup.run_id, run_dir);
  }
  const fs::path bin = own_executable_dir();
  const std::vector<std::string> child_env = {
      "GRAPHPROX_DDS_DOMAIN=" + std::to_string(setup.transport.domain_id),
      "GRAPHPROX_DDS_PARTITION=" + setup.transport.partition};
  const fs::path learner_log = fs::path(run_dir) / "logs/learner.log";

  std::vector<std::string> learner_argv = {(bin / "graphprox-learner").string(),
                                           "--config",
                                           a.config,
                                           "--run-dir",
                                           run_dir,
                                           "--checkpoint-period",
                                           std::to_string(a.checkpoint_period_s)};
  if (a.resume) learner_argv.push_back("--resume");
  if (!a.init_policy.empty())
    learner_argv.insert(learner_argv.end(), {"--init-policy", a.init_policy});
  if (a.target_success > 0)
    learner_argv.insert(learner_argv.end(), {"--target-success", std::to_string(a.target_success)});
  if (a.max_wall_s > 0)
    learner_argv.insert(learner_argv.end(), {"--max-wall", std::to_string(a.max_wall_s)});

  if (a.learners > 1) {
    const std::string rendezvous = "127.0.0.1:" + std::to_string(free_loopback_port());
    learner_argv.insert(learner_argv.end(),
                        {"--world-size", std::to_string(a.learners), "--rendezvous", rendezvous});
  }
  const auto rank_log = [&](int rank) {
    return rank == 0 ? learner_log
                     : fs::path(run_dir) / "logs" / ("learner-" + std::to_string(rank) + ".log");
  };

  transport::install_stop_signals(transport::SecondSignal::kCount);
  std::vector<ChildProcess> learners;  // by rank
  for (int rank = 0; rank < a.learners; ++rank) {
    ChildOptions learner_options{child_env, rank_log(rank).string()};
    learner_options.own_process_group = true;
    std::vector<std::string> argv = learner_argv;
    if (a.learners > 1) argv.insert(argv.end(), {"--rank", std::to_string(rank)});
    learners.emplace_back(argv, learner_options);
  }
  ChildProcess& learner = learners[0];
  const auto start_actor = [&](int id) {
    ChildOptions o{
        child_env,
        (fs::path(run_dir) / "logs" / ("actor-" + std::to_string(id) + ".log")).string()};
    o.own_process_group = true;
    return ChildProcess({(bin / "graphprox-actor").string(), "--config", a.config, "--actor-id",
                         std::to_string(id)},
                        o);
  };
  std::cout << "run '" << setup.run_id << "': DDS domain " << setup.transport.domain_id
            << ", partition " << setup.transport.partition << ", logs in " << run_dir << "/logs\n"
            << "watch it with: graphprox monitor --run-dir " << run_dir << std::endl;

  transport::DdsNode node(setup.run_id, "train", setup.transport);
  transport::StatusReader status = node.reader<graphprox::proto::Status>();
  std::vector<ChildProcess> actors;
  int restarts = 0;
  bool stopping = false;
  // Actors start once the learner's own status arrives: it has checked the
  // run folder and that no other learner holds the run.
  bool learner_ready = false;
  while (true) {
    if (auto s = status.take(0.2)) {
      if (!learner_ready && s->message.learner().pid() == static_cast<uint32_t>(learner.pid())) {
        learner_ready = true;
        for (int i = 0; i < a.actors && !stopping; ++i) actors.push_back(start_actor(i));
        std::cout << "learner ready (pid " << learner.pid() << "): started " << actors.size()
                  << " actors" << std::endl;
      }
      if (learner_ready) std::cout << progress_line(s->message) << std::endl;
    }
    if (transport::stop_signal_count() >= 2) {
      std::cout << "aborting: killing the learner and the actors (no final checkpoint)"
                << std::endl;
      for (ChildProcess& rank : learners) rank.stop(milliseconds(0));
      for (ChildProcess& actor : actors) actor.stop(milliseconds(0));
      node.shutdown();
      return 130;
    }
    if (transport::stop_requested() && !stopping) {
      std::cout << "stopping: asking the learner to finish (final checkpoint and export); "
                   "Ctrl-C again aborts"
                << std::endl;
      for (ChildProcess& rank : learners) rank.signal(SIGTERM);
      stopping = true;
    }
    if (!learner.running()) break;
    for (size_t i = 0; i < actors.size(); ++i) {
      if (actors[i].running() || stopping) continue;
      const ChildExit e = *actors[i].exit();
      if (e.exited && e.status == 0) continue;  // told to stop
      if (restarts >= a.max_restarts) continue;
      ++restarts;
      std::cout << "actor " << i << " ended (" << e.describe() << "), restarting (" << restarts
                << " restarts)\n";
      actors[i] = start_actor(static_cast<int>(i));
    }
  }
  const ChildExit learner_exit = *learner.exit();
  while (auto s = status.take(0.0)) std::cout << progress_line(s->message) << std::endl;
  node.shutdown();
  // The learner sent STOP; give the actors time to see it.
  int actor_failures = 0;
  for (size_t i = 0; i < actors.size(); ++i) {
    auto e = actors[i].wait_for(milliseconds(10000));
    const ChildExit end = e ? *e : actors[i].stop(milliseconds(5000));
    if (!(end.exited && end.status == 0)) {
      ++actor_failures;
      std::cout << "actor " << i << ": " << end.describe() << "\n";
    }
  }
  report_learner_end("learner", learner_exit, learner_log);
  for (int rank = 1; rank < a.learners; ++rank) {
    auto e = learners[rank].wait_for(milliseconds(10000));
    const ChildExit end = e ? *e : learners[rank].stop(milliseconds(5000));
    report_learner_end("learner rank " + std::to_string(rank), end, rank_log(rank));
  }
  std::cout << "actor restarts: " << restarts << "\n";
  if (learner_exit.exited && learner_exit.status == 0) {
    std::cout << "policy: " << (fs::path(run_dir) / "policy.pt").string() << "\n";
  }
  if (!learner_exit.exited) return 1;
  return learner_exit.status != 0 ? learner_exit.status : (actor_failures ? 1 : 0);
}

}  // namespace

Action add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* cmd = app.add_subcommand("train", "Train on this host: a learner and N actors");
  cmd->add_option("--config", args->config, "Run configuration (.textproto)")->required();
  cmd->add_option("--actors", args->actors, "Actor processes (default 2)")
      ->check(CLI::Range(1, 60));
  cmd->add_option("--learners", args->learners,
                  "Data-parallel learner ranks (default 1); each trains a share of the chunks")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--run-dir", args->run_dir, "Run folder (default runs/<run id>)");
  cmd->add_option("--partition", args->partition,
                  "DDS partition of the run (default: one of the run folder's own; give "
                  "graphprox.<run id> to let actors started elsewhere join)");
  CLI::Option* resume =
      cmd->add_flag("--resume", args->resume, "Continue from the newest checkpoint in the run dir");
  cmd->add_option("--init-policy", args->init_policy,
                  "Start a new run from this exported policy's network weights")
      ->check(CLI::ExistingFile)
      ->excludes(resume);
  cmd->add_option("--checkpoint-period", args->checkpoint_period_s, "Seconds between checkpoints")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--target-success", args->target_success,
                  "Stop when the rolling success rate reaches this percent")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--max-wall", args->max_wall_s,
                  "Stop after this many seconds of this sitting (a resumed run's earlier "
                  "time does not count)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-restarts", args->max_restarts, "Actor restarts allowed in all")
      ->check(CLI::NonNegativeNumber);
  return [args] { return run_train(*args); };
}

}  // namespace gp::cli
