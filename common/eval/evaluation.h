#pragma once
// Runs methods on the same seeded tasks and summarises them: the paper's
// Table 1 columns (mean and standard deviation over episodes) plus
// all-success rate, sum of costs, decision and solve time and timeouts.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/run_config.h"
#include "eval/controller.h"
#include "sim/episode_metrics.h"
#include "sim/episode_trace.h"
#include "util/stats.h"

namespace gp {

struct EpisodeResult {
  EpisodeMetrics metrics;
  double decision_ms = 0.0;  // mean wall time of one act() call
  double solve_s = 0.0;      // begin_episode() plus every act() of the episode
  bool timed_out = false;
  // Sum over robots of the start-to-goal distance: the sum of costs' lower
  // bound. 0 in lifelong mode, where goals change.
  int64_t shortest_sum = 0;
  bool lifelong = false;  // goals kept coming (sim.lifelong_goals)
};

struct MethodSummary {
  std::string method;
  std::string policy;  // the policy file a learned method ran; empty otherwise
  int episodes = 0;
  MeanStd success_rate;      // percent of robots on goal at the end
  MeanStd all_success_rate;  // percent of episodes where every robot arrived
  MeanStd makespan;
  MeanStd sum_of_costs;
  MeanStd collisions;
  // Robots walled off from their goals by robots parked on theirs, per
  // episode (EpisodeMetrics::walled_off).
  MeanStd walled_off;
  MeanStd avg_path_length;  // over episodes where at least one robot arrived
  // Sum of costs over the sum of shortest paths, over the episodes where
  // every robot arrived (NaN when none did).
  MeanStd soc_over_shortest;
  // Lifelong mode (goals keep coming): goals reached per step; per goal,
  // the steps from assignment to arrival (each episode's mean and 95th
  // percentile); prevented conflicts per robot-step.
  bool lifelong = false;
  MeanStd throughput, service_mean, service_p95, collisions_per_robot_step;
  MeanStd tasks_per_step;  // lifelong: tasks finished per step (a Robot Runners task counts once)
  MeanStd decision_ms;
  MeanStd solve_s;
  int timeouts = 0;
  std::vector<EpisodeResult> per_episode;
};

struct EvalOptions {
  int episodes = 100;
  uint64_t seed = 1;  // seeds the tasks and each method's own randomness
  // Called after each episode (0-based index) with its result, e.g. to show progress.
  std::function<void(int, const EpisodeResult&)> on_episode;
};

// Seed of a method's own randomness in episode e of an evaluation with
// `seed`; independent of the task's. Plan and render use it too, so their
// episode 0 is the evaluation's.
uint64_t method_seed(uint64_t seed, uint64_t episode);

// One episode of `task` driven by `controller`, every frame recorded: what
// plan and render show. `episode` and `seed` are as evaluate() gives them for
// episode e (e and method_seed(seed, e)), so the two reproduce it.
struct RecordedEpisode {
  EpisodeTrace trace;
  double solve_s = 0.0;  // begin_episode() plus every act()
  bool timed_out = false;
};
RecordedEpisode record_episode(WarehouseSim& sim, Controller& controller, const Task& task,
                               uint64_t episode, uint64_t seed);

// Episode e of every method runs task e of setup.make_tasks(seed).
MethodSummary evaluate(const RunSetup& setup, Controller& controller, const EvalOptions& options);

MethodSummary summarise(const std::string& method, std::vector<EpisodeResult> episodes);

// A lifelong episode in a line: "G goals reached, T goals/step, service
// mean M steps (p95 P)" (the nearest-rank 95th percentile).
std::string lifelong_summary(const EpisodeMetrics& m);
// Where a lifelong run's goals come from, e.g. "uniform free cells".
std::string lifelong_goal_source(const SimConfig& sim);

// The table printed by `graphprox eval`.
std::string format_table(const std::vector<MethodSummary>& summaries);

// The eval JSON (docs/design.md, "Eval JSON"): {"tasks": {...}, "methods": {"<name>": {...}}}.
std::string eval_json(const RunSetup& setup, const EvalOptions& options,
                      const std::vector<MethodSummary>& summaries);

}  // namespace gp
