// graphprox eval: every method on the same seeded tasks, one table.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/progress.h"
#include "cli/setup_flags.h"
#include "config/run_config.h"
#include "eval/evaluation.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

struct EvalArgs {
  std::vector<std::string> methods;
  SetupFlags setup;
  std::string json;
  int episodes = 0;
  long long seed = -1;
  std::vector<std::string> assigners;
  bool quiet = false;
};

// --assigner: the setups to run every method under, one per task assigner
// (each method is then named "METHOD (ASSIGNER)"); just `setup` without it.
std::vector<std::pair<std::string, RunSetup>> assigner_setups(const EvalArgs& a,
                                                              const RunSetup& setup) {
  if (a.assigners.empty()) return {{"", setup}};
  const LifelongTasks* tasks = setup.sim.lifelong_tasks.get();
  if (!tasks || tasks->kind != GoalSourceKind::kQueue) {
    throw InputError("--assigner", 0,
                     "applies to lifelong task queues (a task file that starts with 'queue', or "
                     "a Robot Runners problem); this setup's goals come from " +
                         lifelong_goal_source(setup.sim));
  }
  std::vector<std::pair<std::string, RunSetup>> out;
  for (const std::string& name : a.assigners) {
    const std::optional<TaskAssigner> assigner = parse_task_assigner(name);
    if (!assigner)
      throw InputError("--assigner", 0, "'" + name + "' is not in {first_come,nearest}");
    for (const auto& [seen, _] : out)
      if (seen == name) throw InputError("--assigner", 0, "'" + name + "' is listed twice");
    auto t = std::make_shared<LifelongTasks>(*tasks);
    t->assigner = *assigner;
    RunSetup s = setup;
    s.sim.lifelong_tasks = std::move(t);
    out.emplace_back(name, std::move(s));
  }
  return out;
}

int run_eval(const EvalArgs& a, CLI::App& cmd) {
  const RunSetup setup = make_setup(a.setup, cmd);
  EvalOptions options;
  options.episodes = cmd.count("--episodes") ? a.episodes : setup.eval_episodes;
  options.seed = cmd.count("--seed") ? static_cast<uint64_t>(a.seed) : setup.eval_seed;
  if (options.episodes < 1) throw InputError("--episodes", 0, "must be at least 1");
  if (cmd.count("--seed") && a.seed < 0) throw InputError("--seed", 0, "must be >= 0");

  std::vector<std::unique_ptr<Controller>> controllers;
  std::vector<std::string> policies;  // per controller: the policy file it runs, or empty
  for (size_t i = 0; i < a.methods.size(); ++i) {
    const std::string& m = a.methods[i];
    if (std::find(a.methods.begin(), a.methods.begin() + i, m) != a.methods.begin() + i) {
      throw InputError("--method", 0, "method '" + m + "' is listed twice");
    }
    controllers.push_back(make_method(m, setup, a.setup, cmd, &policies.emplace_back()));
  }
  const auto setups = assigner_setups(a, setup);
  // Checked before hours of evaluation; an earlier file is replaced only at the end.
  if (!a.json.empty()) check_output(a.json, "--json");

  std::cout << "map: " << setup.map_source << " (" << setup.map->width() << "x"
            << setup.map->height() << ", " << setup.map->num_nodes() << " free cells)\n"
            << "tasks: " << setup.make_tasks(options.seed)->describe() << "\n"
            << "episodes: " << options.episodes << ", time limit " << setup.sim.max_steps
            << " steps"
            << (setup.sim.lifelong_goals
                    ? ", lifelong goals from " + lifelong_goal_source(setup.sim)
                : setup.sim.goal_rule == GoalRule::kStandard ? std::string(", standard goal rule")
                                                             : std::string())
            << "\n\n";
  std::vector<MethodSummary> summaries;
  Progress progress("eval", a.quiet);
  options.on_episode = [&](int e, const EpisodeResult& r) { progress.episode_done(e, r); };
  for (const auto& [assigner, s] : setups) {
    for (size_t i = 0; i < controllers.size(); ++i) {
      Controller* c = controllers[i].get();
      const std::string name = assigner.empty() ? c->name() : c->name() + " (" + assigner + ")";
      spdlog::info("evaluating {} on {} episodes", name, options.episodes);
      progress.begin(name, options.episodes);
      summaries.push_back(evaluate(s, *c, options));
      summaries.back().method = name;
      summaries.back().policy = policies[i];
      progress.end();
    }
  }
  std::cout << format_table(summaries);
  if (!a.json.empty()) {
    write_output(a.json, eval_json(setup, options, summaries), "--json");
    spdlog::info("wrote {}", a.json);
  }
  return 0;
}

}  // namespace

Action add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd =
      app.add_subcommand("eval", "Run methods on the same seeded tasks and print a table");
  cmd->add_option("--method", args->methods, "Methods, comma separated (" + method_names() + ")")
      ->required()
      ->delimiter(',');
  add_setup_flags(*cmd, args->setup);
  cmd->add_option("--episodes", args->episodes, "Episodes per method (default: config, else 100)");
  cmd->add_option("--seed", args->seed, "Task seed (default: config, else 1)");
  cmd->add_option("--assigner", args->assigners,
                  "Lifelong task queues: run every method under each of these task assigners "
                  "(first_come, nearest), comma separated")
      ->delimiter(',');
  cmd->add_option("--json", args->json, "Also write the results as JSON to this file");
  add_quiet_flag(*cmd, args->quiet);
  return [args, cmd] { return run_eval(*args, *cmd); };
}

}  // namespace gp::cli
