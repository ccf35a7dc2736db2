// graphprox eval: every method on the same seeded tasks, one table.

#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "config/run_config.h"
#include "eval/evaluation.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

struct EvalArgs {
  std::vector<std::string> methods;
  std::string config, map, scen, json;
  int agents = 0;
  int episodes = 0;
  long long seed = -1;
  int max_steps = 0;
};

RunSetup make_setup(const EvalArgs& a, CLI::App& cmd) {
  const bool from_config = !a.config.empty();
  if (from_config && (!a.map.empty() || !a.scen.empty())) {
    throw InputError("--config", 0, "give either --config or --map/--scen, not both");
  }
  RunSetup setup;
  if (from_config) {
    setup = load_run_config(a.config);
    if (cmd.count("--agents")) set_robots(setup, a.agents, "--agents", 0);
  } else {
    if (a.map.empty() && a.scen.empty())
      throw InputError("--map", 0, "give --config, or --map [--scen] --agents N");
    if (!cmd.count("--agents")) throw InputError("--agents", 0, "required with --map/--scen");
    setup = setup_from_files(a.map, a.scen, a.agents);
  }
  if (cmd.count("--max-steps")) {
    if (a.max_steps < 1)
      throw InputError("--max-steps", 0, "must be at least 1, got " + std::to_string(a.max_steps));
    setup.sim.max_steps = a.max_steps;
  }
  return setup;
}

int run_eval(const EvalArgs& a, CLI::App& cmd) {
  const RunSetup setup = make_setup(a, cmd);
  EvalOptions options;
  options.episodes = cmd.count("--episodes") ? a.episodes : setup.eval_episodes;
  options.seed = cmd.count("--seed") ? static_cast<uint64_t>(a.seed) : setup.eval_seed;
  if (options.episodes < 1) throw InputError("--episodes", 0, "must be at least 1");
  if (cmd.count("--seed") && a.seed < 0) throw InputError("--seed", 0, "must be >= 0");

  std::vector<std::unique_ptr<Controller>> controllers;
  for (const std::string& m : a.methods) controllers.push_back(make_controller(m));
  std::ofstream json_out;
  if (!a.json.empty()) {
    json_out.open(a.json);
    if (!json_out) throw InputError(a.json, 0, "cannot create --json output file");
  }

  std::cout << "map: " << setup.map_source << " (" << setup.map->width() << "x"
            << setup.map->height() << ", " << setup.map->num_nodes() << " free cells)\n"
            << "tasks: " << setup.make_tasks(options.seed)->describe() << "\n"
            << "episodes: " << options.episodes << ", time limit " << setup.sim.max_steps
            << " steps" << (setup.sim.lifelong_goals ? ", lifelong goals" : "") << "\n\n";
  std::vector<MethodSummary> summaries;
  for (auto& c : controllers) {
    spdlog::info("evaluating {} on {} episodes", c->name(), options.episodes);
    summaries.push_back(evaluate(setup, *c, options));
  }
  std::cout << format_table(summaries);
  if (json_out.is_open()) {
    json_out << eval_json(setup, options, summaries);
    if (!json_out.flush()) throw InputError(a.json, 0, "write failed");
    spdlog::info("wrote {}", a.json);
  }
  return 0;
}

}  // namespace

Action add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd =
      app.add_subcommand("eval", "Run methods on the same seeded tasks and print a table");
  cmd->add_option("--method", args->methods, "Methods, comma separated (" + known_methods() + ")")
      ->required()
      ->delimiter(',');
  cmd->add_option("--config", args->config, "Run configuration (.textproto)");
  cmd->add_option("--map", args->map, "MovingAI .map file");
  cmd->add_option("--scen", args->scen, "MovingAI .scen file (its first N rows are episode 0)");
  cmd->add_option("--agents", args->agents, "Number of robots (overrides the config)");
  cmd->add_option("--episodes", args->episodes, "Episodes per method (default: config, else 100)");
  cmd->add_option("--seed", args->seed, "Task seed (default: config, else 1)");
  cmd->add_option("--max-steps", args->max_steps, "Episode time limit (default: config, else 500)");
  cmd->add_option("--json", args->json, "Also write the results as JSON to this file");
  return [args, cmd] { return run_eval(*args, *cmd); };
}

}  // namespace gp::cli
