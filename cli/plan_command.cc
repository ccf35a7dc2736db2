// graphprox plan: one instance (an episode of `eval`, the first unless --episode), rolled out by a
// method's Controller in the simulator, written as the plan JSON of
// planners/plan.h.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/progress.h"
#include "cli/setup_flags.h"
#include "config/run_config.h"
#include "eval/controller.h"
#include "eval/evaluation.h"
#include "eval/planner_controller.h"
#include "planners/plan.h"
#include "planners/plan_validator.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

struct PlanArgs {
  std::string method, out;
  SetupFlags setup;
  long long seed = -1;
  int episode = 1;
  bool quiet = false;
};

// The executed episode as a plan: each robot's cells up to its arrival (it
// stays on its goal afterwards; under the standard rule its last arrival,
// after which it stays), or every simulated step if it never arrived (or,
// under the standard rule, left its goal again); plan.h's plan JSON says
// why this keeps the tool's metrics.
Plan plan_of(const EpisodeTrace& trace, GoalRule rule, PlanOutcome& outcome) {
  Plan plan;
  plan.paths.resize(trace.robots());
  outcome.arrival.assign(trace.robots(), std::nullopt);
  const int last = trace.frames() - 1;
  for (int i = 0; i < trace.robots(); ++i) {
    auto& path = plan.paths[i];
    int end = last;
    if (rule == GoalRule::kStandard) {
      // The first frame of the final stretch on the goal.
      int t = last;
      while (t >= 0 && trace.positions(t)[i] == trace.goals(t)[i]) --t;
      if (t < last) {
        end = t + 1;
        outcome.arrival[i] = end;
      }
    }
    for (int t = 0; t <= end; ++t) {
      path.push_back(trace.positions(t)[i]);
      if (rule == GoalRule::kStay && path.back() == trace.goals(t)[i]) {
        outcome.arrival[i] = t;
        break;
      }
    }
  }
  return plan;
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

  // Episode a.episode of `graphprox eval --seed S`.
  Progress progress("plan", a.quiet);
  progress.begin(controller->name(), 1);
  const RecordedTask run = record_eval_episode(setup, *controller, seed, a.episode);
  const Task& task = run.task;
  const RecordedEpisode& episode = run.recorded;
  const EpisodeTrace& trace = episode.trace;
  const EpisodeMetrics& m = trace.metrics();
  progress.episode_done(0, EpisodeResult{m, 0.0, episode.solve_s, episode.timed_out});
  progress.end();

  PlanOutcome outcome;
  outcome.seed = seed;
  outcome.episode = a.episode;
  outcome.max_steps = m.max_steps;
  outcome.goal_rule = setup.sim.goal_rule;
  outcome.steps = trace.frames() - 1;
  if (const auto* planner = dynamic_cast<const PlannerController*>(controller.get())) {
    outcome.planner_solved = planner->last_result().solved;
  }
  outcome.timed_out = episode.timed_out;
  outcome.arrived = m.arrived;
  outcome.makespan = m.makespan;
  outcome.sum_of_costs = m.sum_of_costs;
  outcome.moves_of_arrived = m.moves_of_arrived;
  outcome.vertex_collisions = m.vertex_collisions;
  outcome.edge_collisions = m.edge_collisions;
  outcome.illegal_actions = m.illegal_actions;
  outcome.walled_off = m.walled_off;
  outcome.embed_grid = setup.config.map().has_warehouse();
  const Plan plan = plan_of(trace, setup.sim.goal_rule, outcome);
  const PlanCheck check =
      validate_plan(*setup.map, task, plan, /*require_goals=*/false, setup.sim.goal_rule);
  if (!check.ok) throw std::logic_error("the recorded plan breaks the rules: " + check.error);
  // The file's own promise: its paths give the measured costs.
  if (outcome.steps != m.steps || plan.makespan() != m.makespan ||
      plan.sum_of_costs() != m.sum_of_costs) {
    throw std::logic_error("the recorded plan does not reproduce the episode's metrics");
  }

  write_output(a.out,
               plan_json(*setup.map, setup.map_source, controller->name(), task, plan, outcome));
  std::printf("%s: %d/%d arrived, makespan %d, sum of costs %lld, collisions %lld, solve %.3f s\n",
              controller->name().c_str(), m.arrived, m.robots, m.makespan,
              static_cast<long long>(m.sum_of_costs), static_cast<long long>(m.collisions()),
              episode.solve_s);
  std::fflush(stdout);
  if (!m.all_arrived()) {
    std::cerr << "warning: " << m.robots - m.arrived << " of " << m.robots
              << " robots did not reach their goal within " << m.max_steps << " steps"
              << (episode.timed_out ? " (the planner hit its time limit)" : "");
    if (m.walled_off > 0)
      std::cerr << "; " << m.walled_off << " of them walled off by robots parked on their goals";
    std::cerr << "\n";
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
  add_episode_flag(*cmd, &args->episode);
  cmd->add_option("--out", args->out, "Where to write the plan JSON")->required();
  add_quiet_flag(*cmd, args->quiet);
  return [args, cmd] { return run_plan(*args, *cmd); };
}

}  // namespace gp::cli
