// graphprox check: validates a run config without running anything. The
// loader every command uses reads it (so the referenced .map and .scen files
// are opened and parsed, and the robots must fit the map or scenario), the
// first task is drawn for the training and evaluation seeds, and a short
// summary is printed.

#include <iostream>
#include <stdexcept>

#include "cli/commands.h"
#include "config/run_config.h"
#include "eval/evaluation.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

std::string describe_model(const ModelSpec& m) {
  const std::string kind = to_string(m.kind);
  if (m.kind == ModelKind::kGraphProx) {
    const GraphProxConfig& g = m.graphprox;
    return kind + " (" + std::to_string(g.layers) + " layers, width " + std::to_string(g.width) +
           ", actor radius " + std::to_string(g.actor_radius) + ", hidden " +
           std::to_string(g.hidden) + ", " + to_string(g.update) + " update, " +
           to_string(g.critic) + " critic" +
           (g.intent_rounds > 0 ? ", intent rounds " + std::to_string(g.intent_rounds) : "") +
           (g.reserved_intents ? ", ranked, reserved"
            : g.ranked_intents ? ", ranked"
                               : "") +
           ")";
  }
  const MappoCnnConfig& c = m.mappo_cnn;
  return kind + " (window radius " + std::to_string(c.window_radius) + ", " +
         std::to_string(c.channels) + " channels, " + std::to_string(c.conv_layers) +
         " conv layers, " + std::to_string(c.critic_conv_layers) + " critic conv layers, hidden " +
         std::to_string(c.hidden) + ")";
}

// Task 0 of `seed`, as train and eval would draw it.
void draw_first_task(const RunSetup& s, uint64_t seed, const std::string& which) {
  Task t;
  try {
    s.make_tasks(seed)->make(0, t);
  } catch (const std::invalid_argument& e) {
    throw InputError(s.config_path, 0, "tasks: cannot draw the " + which + " tasks: " + e.what());
  }
  if (t.num_robots() != s.robots) {
    throw InputError(s.config_path, 0,
                     "tasks: the " + which + " task has " + std::to_string(t.num_robots()) +
                         " robots, not " + std::to_string(s.robots));
  }
}

int run_check(const std::string& config) {
  const RunSetup s = load_run_config(config);
  draw_first_task(s, s.seed, "training");
  draw_first_task(s, s.eval_seed, "evaluation");
  const int component =
      s.map->largest_component() < 0
          ? 0
          : static_cast<int>(s.map->component_nodes(s.map->largest_component()).size());
  std::cout << config << ": ok\n"
            << "run id:  " << s.run_id << "\n"
            << "map:     " << s.map_source << "\n"
            << "         " << s.map->width() << "x" << s.map->height() << ", " << s.map->num_nodes()
            << " free cells (" << component << " in the largest connected component)\n"
            << "tasks:   " << s.make_tasks(s.seed)->describe() << "\n"
            << "robots:  " << s.robots << " (at most " << max_robots(s) << " fit)\n"
            << (s.sim.lifelong_goals
                    ? "goals:   lifelong, from " + lifelong_goal_source(s.sim) + "\n"
                    : std::string())
            << "model:   " << describe_model(s.model) << "\n"
            << "budget:  "
            << (s.ppo.env_step_budget > 0 ? std::to_string(s.ppo.env_step_budget) + " env steps"
                                          : std::string("none (trains until stopped)"))
            << "; episodes of at most " << s.sim.max_steps << " steps\n"
            << "eval:    " << s.eval_episodes << " episodes, seed " << s.eval_seed << "\n";
  return 0;
}

}  // namespace

Action add_check_command(CLI::App& app) {
  auto config = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Validate a run config without running anything (exit 0 when it is good, 2 if not)");
  cmd->add_option("--config", *config, "Run configuration (.textproto)")->required();
  return [config] { return run_check(*config); };
}

}  // namespace gp::cli
