// graphprox train: the main job on one host. Starts graphprox-learner and N
// graphprox-actor processes (next to this binary), shows the learner's
// status as it arrives, restarts actors that crash, and on Ctrl-C/SIGTERM
// asks the learner to finish (final checkpoint and export; it then tells the
// actors to stop) so every process exits cleanly.

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "config/run_config.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "util/child_process.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;
using std::chrono::milliseconds;

struct TrainArgs {
  std::string config, run_dir;
  int actors = 2;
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
  char line[360];
  std::snprintf(line, sizeof line,
                "[%6.0fs] v%-5llu steps %-9llu%s | success %5.1f%% return %7.3f (%llu episodes)"
                " | %6.0f samples/s | actors %u%s | %s",
                s.wall_s(), static_cast<unsigned long long>(s.policy_version()),
                static_cast<unsigned long long>(s.env_steps()), progress.c_str(), s.success_rate(),
                s.episode_return(), static_cast<unsigned long long>(s.episodes()),
                s.samples_per_s(), s.actors_alive(), lost.c_str(), s.phase().c_str());
  return line;
}

int run_train(const TrainArgs& a) {
  RunSetup setup = load_run_config(a.config);  // bad configs fail here, before any process
  transport::apply_domain_override(setup.transport);
  const std::string run_dir = a.run_dir.empty() ? "runs/" + setup.run_id : a.run_dir;
  std::error_code ec;
  fs::create_directories(fs::path(run_dir) / "logs", ec);
  if (ec) throw InputError(run_dir, 0, "cannot create the run dir: " + ec.message());
  const fs::path bin = own_executable_dir();
  const std::string domain_env =
      "GRAPHPROX_DDS_DOMAIN=" + std::to_string(setup.transport.domain_id);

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

  transport::install_stop_signals();
  ChildProcess learner(learner_argv,
                       {{domain_env}, (fs::path(run_dir) / "logs/learner.log").string()});
  const auto start_actor = [&](int id) {
    return ChildProcess(
        {(bin / "graphprox-actor").string(), "--config", a.config, "--actor-id",
         std::to_string(id)},
        {{domain_env},
         (fs::path(run_dir) / "logs" / ("actor-" + std::to_string(id) + ".log")).string()});
  };
  std::vector<ChildProcess> actors;
  for (int i = 0; i < a.actors; ++i) actors.push_back(start_actor(i));
  std::cout << "run '" << setup.run_id << "': learner + " << a.actors << " actors, DDS domain "
            << setup.transport.domain_id << ", logs in " << run_dir << "/logs\n";

  transport::DdsNode node(setup.run_id, "train", setup.transport);
  transport::StatusReader status = node.reader<graphprox::proto::Status>();
  int restarts = 0;
  bool stopping = false;
  while (true) {
    if (auto s = status.take(0.2)) std::cout << progress_line(s->message) << std::endl;
    if (transport::stop_requested() && !stopping) {
      std::cout << "stopping: asking the learner to finish (final checkpoint and export)\n";
      learner.signal(SIGTERM);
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
  std::cout << "learner: " << learner_exit.describe() << "; actor restarts: " << restarts << "\n";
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
  cmd->add_option("--run-dir", args->run_dir, "Run folder (default runs/<run id>)");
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
  cmd->add_option("--max-wall", args->max_wall_s, "Stop after this many seconds")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-restarts", args->max_restarts, "Actor restarts allowed in all")
      ->check(CLI::NonNegativeNumber);
  return [args] { return run_train(*args); };
}

}  // namespace gp::cli
