// graphprox-actor --config F --actor-id N: one actor service
// (actor/actor_service.h).

#include <CLI/CLI.hpp>

#include "actor/actor_service.h"
#include "model/torch_runtime.h"
#include "util/command_main.h"
#include "util/logging.h"
#include "util/version.h"

int main(int argc, char** argv) {
  CLI::App app{"GraphProx actor: a shard of warehouse simulators publishing trajectories"};
  app.set_version_flag("--version", std::string("graphprox-actor ") + gp::kVersion);
  gp::ActorOptions o;
  std::string log_level = "info";
  app.add_option("--config", o.config_path, "Run configuration (.textproto)")->required();
  app.add_option("--actor-id", o.actor_id, "This actor's id (seeds its simulators)")->required();
  app.add_option("--max-wall", o.max_wall_s, "Stop after this many seconds")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  return gp::run_command_line(app, argc, argv, [&] {
    gp::setup_logging("actor-" + std::to_string(o.actor_id), log_level);
    gp::configure_torch_runtime();
    return gp::run_actor(o);
  });
}
