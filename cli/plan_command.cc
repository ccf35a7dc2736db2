// graphprox plan: one instance (task 0 of the seeded tasks), rolled out by a
// method's Controller in the simulator, written as the plan JSON (docs/design.md,
// "Plan JSON").

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/setup_flags.h"
#include "config/run_config.h"
#include "eval/controller.h"
#include "eval/evaluation.h"
#include "planners/plan.h"
#include "planners/plan_validator.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

struct PlanArgs {
  std::string method, out;
  SetupFlags setup;
  long long seed = -1;
};

// Drops trailing waits: a robot stays on its last cell, so the plan means the
// same, and an arrived robot's path ends on the step it reached its goal.
void trim(std::vector<int32_t>& path) {
  while (path.size() > 1 && path[path.size() - 1] == path[path.size() - 2]) path.pop_back();
}

int run_plan(const PlanArgs& a, CLI::App& cmd) {
  const RunSetup setup = make_setup(a.setup, cmd);
  if (setup.sim.lifelong_goals) {
    throw InputError(setup.config_path.empty() ? "--config" : setup.config_path, 0,
                     "plan: lifelong goals have no single joint plan; turn them off");
  }
  const uint64_t seed = seed_flag(a.seed, setup, cmd);
  std::unique_ptr<Controller> controller = make_method(a.method, setup, a.setup, cmd);
  // Checked before the search; an earlier file is replaced only at the end.
  check_output(a.out);

  // Episode 0 of `graphprox eval --seed S`.
  const EpisodeZero run = record_episode_zero(setup, *controller, seed);
  const Task& task = run.task;
  const RecordedEpisode& episode = run.recorded;
  const EpisodeTrace& trace = episode.trace;
  Plan plan;
  plan.paths.resize(trace.robots());
  for (int t = 0; t < trace.frames(); ++t)
    for (int i = 0; i < trace.robots(); ++i) plan.paths[i].push_back(trace.positions(t)[i]);
  for (auto& p : plan.paths) trim(p);
  const PlanCheck check = validate_plan(*setup.map, task, plan, /*require_goals=*/false);
  if (!check.ok) throw std::logic_error("the recorded plan breaks the rules: " + check.error);

  write_output(a.out, plan_json(*setup.map, setup.map_source, controller->name(), task, plan));
  const EpisodeMetrics& m = trace.metrics();
  std::printf("%s: %d/%d arrived, makespan %d, sum of costs %lld, collisions %lld, solve %.3f s\n",
              controller->name().c_str(), m.arrived, m.robots, m.makespan,
              static_cast<long long>(m.sum_of_costs), static_cast<long long>(m.collisions()),
              episode.solve_s);
  std::fflush(stdout);
  if (!m.all_arrived()) {
    std::cerr << "warning: " << m.robots - m.arrived << " of " << m.robots
              << " robots did not reach their goal within " << m.max_steps << " steps"
              << (episode.timed_out ? " (the planner hit its time limit)" : "") << "\n";
  }
  spdlog::info("wrote {}", a.out);
  return 0;
}

}  // namespace

Action add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd =
      app.add_subcommand("plan", "Solve or roll out one instance and write the joint plan as JSON");
  cmd->add_option("--method", args->method, "Method (" + method_names() + ")")->required();
  add_setup_flags(*cmd, args->setup);
  cmd->add_option("--seed", args->seed, "Task and method seed (default: config, else 1)");
  cmd->add_option("--out", args->out, "Where to write the plan JSON")->required();
  return [args, cmd] { return run_plan(*args, *cmd); };
}

}  // namespace gp::cli
