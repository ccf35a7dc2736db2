// graphprox-learner --config F --run-dir D [--resume | --init-policy P]
//   [--rank R --world-size W --rendezvous HOST:PORT]: the learner service
// (learner/learner_service.h).

#include <CLI/CLI.hpp>

#include "learner/learner_service.h"
#include "model/torch_runtime.h"
#include "util/command_main.h"
#include "util/logging.h"
#include "util/version.h"

int main(int argc, char** argv) {
  CLI::App app{"GraphProx learner: PPO on trajectories from the actors, weights back over DDS"};
  app.set_version_flag("--version", std::string("graphprox-learner ") + gp::kVersion);
  gp::LearnerOptions o;
  std::string log_level = "info";
  app.add_option("--config", o.config_path, "Run configuration (.textproto)")->required();
  app.add_option("--run-dir", o.run_dir, "Folder for checkpoints, metrics.jsonl, policy.pt")
      ->required();
  app.add_flag("--resume", o.resume, "Continue from the newest checkpoint in the run dir");
  app.add_option("--init-policy", o.init_policy,
                 "Start a new run from this exported policy's network weights");
  app.add_option("--checkpoint-period", o.checkpoint_period_s, "Seconds between checkpoints")
      ->check(CLI::PositiveNumber);
  app.add_option("--keep-checkpoints", o.keep_checkpoints, "Checkpoints kept")
      ->check(CLI::Range(1, 1000));
  app.add_option("--status-period", o.status_period_s, "Seconds between status messages")
      ->check(CLI::PositiveNumber);
  app.add_option("--target-success", o.target_success,
                 "Stop when the rolling success rate reaches this percent")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--max-wall", o.max_wall_s,
                 "Stop after this many seconds of this sitting (a resumed run's earlier "
                 "time does not count)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--actor-timeout", o.actor_timeout_s,
                 "Seconds without a heartbeat before an actor counts as lost (default 5)")
      ->check(CLI::PositiveNumber);
  app.add_option("--rank", o.ranks.rank, "This learner's rank among --world-size (default 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--world-size", o.ranks.world_size,
                 "Data-parallel learner ranks training together (default 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--rendezvous", o.ranks.rendezvous,
                 "HOST:PORT where rank 0 serves the ranks' store (with --world-size > 1)");
  app.add_option("--rank-address", o.ranks.address,
                 "This rank's address for the ranks' connections (default 127.0.0.1)");
  app.add_option("--rank-timeout", o.ranks.timeout_s,
                 "Seconds a rank waits for the others before the run fails (default 60)")
      ->check(CLI::PositiveNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  return gp::run_command_line(app, argc, argv, [&] {
    gp::setup_logging("learner", log_level);
    gp::configure_torch_runtime();
    return gp::run_learner(o);
  });
}
