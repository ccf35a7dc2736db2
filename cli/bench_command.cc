// graphprox bench: throughput figures. Prints, asserts nothing.

#include <chrono>
#include <iostream>

#include "cli/bench_planners.h"
#include "cli/bench_transport.h"
#ifdef GRAPHPROX_WITH_TORCH
#include "cli/bench_learner.h"
#include "cli/bench_model.h"
#include "cli/bench_service.h"
#endif
#include "cli/commands.h"
#include "sim/random_walk.h"
#include "sim/vec_sim.h"
#include "util/input_error.h"
#include "util/json_writer.h"
#include "warehouse/warehouse_generator.h"

namespace gp::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct SimBenchResult {
  std::string name;
  int envs = 0;
  int robots = 0;
  double agent_steps_per_s = 0;      // random-walk policy and simulator step
  double sim_agent_steps_per_s = 0;  // simulator step alone
  uint64_t episodes = 0;
};

SimBenchResult bench_sim_case(const std::string& name, const WarehouseSpec& spec, int robots,
                              int envs, double seconds) {
  auto map = std::make_shared<const GridMap>(generate_warehouse(spec));
  VecSim sims(map, SimConfig{}, std::make_unique<RandomTaskSource>(map, robots, 1), envs, 1);
  sims.reset();
  std::vector<uint8_t> actions(static_cast<size_t>(envs) * robots);
  Rng rng(7);
  const auto policy = [&] {
    for (int k = 0; k < envs; ++k)
      random_walk_actions(sims.env(k), rng, actions.data() + k * robots);
  };
  for (int i = 0; i < 200; ++i) {  // warm up caches and branch predictors
    policy();
    sims.step(actions.data());
  }
  double stepping = 0.0;
  uint64_t calls = 0;
  const uint64_t episodes_before = sims.episodes_started();
  const auto start = Clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    for (int i = 0; i < 50; ++i) {
      policy();
      const auto t0 = Clock::now();
      sims.step(actions.data());
      stepping += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    calls += 50;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  SimBenchResult r;
  r.name = name;
  r.envs = envs;
  r.robots = robots;
  const double agent_steps = static_cast<double>(calls) * envs * robots;
  r.agent_steps_per_s = agent_steps / elapsed;
  r.sim_agent_steps_per_s = agent_steps / stepping;
  r.episodes = sims.episodes_started() - episodes_before;
  return r;
}

int run_bench_sim(bool json, double seconds) {
  WarehouseSpec small;  // defaults: 40x40, 2-wide aisles
  WarehouseSpec large = small;
  large.width = 160;
  large.height = 60;
  std::vector<SimBenchResult> results = {
      bench_sim_case("40x40/30", small, 30, 64, seconds),
      bench_sim_case("160x60/300", large, 300, 8, seconds),
  };
  if (json) {
    JsonWriter w;
    w.begin_object();
    w.key("agent_steps_per_s").value(results[0].agent_steps_per_s);
    w.key("cases").begin_array();
    for (const auto& r : results) {
      w.begin_object().key("case").value(r.name).key("envs").value(r.envs).key("robots").value(
          r.robots);
      w.key("agent_steps_per_s").value(r.agent_steps_per_s);
      w.key("sim_only_agent_steps_per_s").value(r.sim_agent_steps_per_s);
      w.key("episodes_finished").value(static_cast<unsigned long long>(r.episodes));
      w.end_object();
    }
    w.end_array().end_object();
    std::cout << w.str() << "\n";
  } else {
    std::cout << "random-walk stepping, one thread, " << seconds << " s per case\n";
    for (const auto& r : results) {
      std::printf(
          "%-12s %3d envs x %3d robots: %8.2f M agent-steps/s (policy + step), %8.2f M "
          "(step only), %llu episodes\n",
          r.name.c_str(), r.envs, r.robots, r.agent_steps_per_s / 1e6,
          r.sim_agent_steps_per_s / 1e6, static_cast<unsigned long long>(r.episodes));
    }
  }
  return 0;
}

}  // namespace

Action add_bench_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("bench", "Print throughput figures");
  cmd->require_subcommand(1);
  auto json = std::make_shared<bool>(false);
  auto seconds = std::make_shared<double>(3.0);
  CLI::App* sim =
      cmd->add_subcommand("sim", "Random-walk simulator stepping, agent-steps per second");
  sim->add_flag("--json", *json, "Print JSON");
  sim->add_option("--seconds", *seconds, "Measuring time per case")->check(CLI::Range(0.1, 600.0));
  auto planners_args = std::make_shared<BenchPlannersArgs>();
  CLI::App* planners = cmd->add_subcommand(
      "planners", "CBS success and solve time on 40x40 warehouses; PIBT ms per step");
  planners->add_option("--cbs-robots", planners_args->cbs_robots, "Robot counts for CBS")
      ->delimiter(',');
  planners->add_option("--pibt-robots", planners_args->pibt_robots, "Robot counts for PIBT")
      ->delimiter(',');
  planners->add_option("--instances", planners_args->instances, "Instances per robot count")
      ->check(CLI::Range(1, 1000));
  planners->add_option("--time-limit", planners_args->time_limit_s, "CBS limit per instance, s")
      ->check(CLI::Range(0.01, 3600.0));
  planners->add_option("--seed", planners_args->seed, "Task seed");
  planners->add_option("--json", planners_args->json_path, "Also write the figures as JSON");
  auto transport_args = std::make_shared<BenchTransportArgs>();
  CLI::App* transport =
      cmd->add_subcommand("transport", "Reliable DDS throughput between two processes on loopback");
  transport->add_option("--seconds", transport_args->seconds, "Writing time per case")
      ->check(CLI::Range(0.1, 600.0));
  transport->add_flag("--json", transport_args->json, "Print JSON");
  transport->add_option("--security", transport_args->security_dir,
                        "DDS Security on, with this deploy/security/make_security.sh folder");
  transport->add_option("--identity", transport_args->identity,
                        "Identity in the --security folder (default GRAPHPROX_SECURITY_IDENTITY)");
  // The reading child process (started by the command itself).
  transport->add_flag("--receive", transport_args->receive)->group("");
  transport->add_option("--run-id", transport_args->run_id)->group("");
  transport->add_option("--domain", transport_args->domain_id)->group("");
#ifdef GRAPHPROX_WITH_TORCH
  auto model_args = std::make_shared<BenchModelArgs>();
  CLI::App* model = cmd->add_subcommand(
      "model",
      "GraphProx network: inference ms per step, training transitions/s, parameters, FLOPs");
  model->add_option("--config", model_args->config,
                    "Run config (map, robots); default configs/warehouse40-30.textproto");
  model->add_option("--seconds", model_args->seconds, "Measuring time per figure")
      ->check(CLI::Range(0.05, 600.0));
  model->add_option("--threads", model_args->threads, "Intra-op threads (LibTorch and OpenBLAS)")
      ->check(CLI::Range(1, 256));
  model
      ->add_option("--minibatch-envs", model_args->minibatch_envs,
                   "Scenes per training minibatch (x the config's robots)")
      ->check(CLI::Range(1, 4096));
  model
      ->add_option("--large-robots", model_args->large_robots,
                   "Robots of the second inference case")
      ->check(CLI::Range(1, 100000));
  model->add_option("--json", model_args->json_path, "Also write the figures as JSON");
  auto learner_args = std::make_shared<BenchLearnerArgs>();
  CLI::App* learner = cmd->add_subcommand(
      "learner",
      "PPO update and rollout rates, chunk ingest vs raw DDS, end-to-end training with N actors");
  learner->add_option("--config", learner_args->config,
                      "Run config; default configs/warehouse40-30.textproto");
  learner->add_option("--updates", learner_args->updates, "Timed PPO updates")
      ->check(CLI::Range(1, 1000));
  learner
      ->add_option("--ingest-seconds", learner_args->ingest_seconds,
                   "Publishing time of each ingest phase")
      ->check(CLI::Range(0.1, 600.0));
  learner->add_option("--publishers", learner_args->publishers, "Synthetic publisher processes")
      ->check(CLI::Range(1, 64));
  learner->add_option("--actors", learner_args->actors, "Actor counts of the end-to-end runs")
      ->delimiter(',')
      ->check(CLI::Range(1, 64));
  learner
      ->add_option("--e2e-seconds", learner_args->e2e_seconds,
                   "Wall time of each end-to-end run (0 skips them)")
      ->check(CLI::Range(0.0, 86400.0));
  learner->add_option("--json", learner_args->json_path, "Also write the figures as JSON");
  // The publisher child process (started by the command itself).
  learner->add_flag("--publish", learner_args->publish)->group("");
  learner->add_option("--chunks", learner_args->chunks_file)->group("");
  learner->add_option("--run-id", learner_args->run_id)->group("");
  learner->add_option("--domain", learner_args->domain_id)->group("");
  learner->add_option("--actor-id", learner_args->actor_id)->group("");

  auto flood_args = std::make_shared<BenchFloodArgs>();
  CLI::App* flood = cmd->add_subcommand(
      "flood", "A learner flooded by synthetic actors: peak memory and drop accounting");
  flood->add_option("--config", flood_args->config,
                    "Run config; default configs/warehouse40-30.textproto");
  flood->add_option("--publishers", flood_args->publishers, "Synthetic actor processes")
      ->check(CLI::Range(1, 60));
  flood->add_option("--seconds", flood_args->seconds, "How long they publish")
      ->check(CLI::Range(0.1, 3600.0));
  flood->add_option("--json", flood_args->json_path, "Also write the figures as JSON");
  flood->add_flag("--publish", flood_args->publish)->group("");
  flood->add_option("--chunks", flood_args->publisher.chunks_file)->group("");
  flood->add_option("--run-id", flood_args->publisher.run_id)->group("");
  flood->add_option("--domain", flood_args->publisher.domain_id)->group("");
  flood->add_option("--actor-id", flood_args->publisher.actor_id)->group("");

  auto soak_args = std::make_shared<BenchSoakArgs>();
  CLI::App* soak = cmd->add_subcommand(
      "soak", "A learner and N actors training: every process's resident memory over time");
  soak->add_option("--config", soak_args->config,
                   "Run config; default configs/warehouse40-30.textproto");
  soak->add_option("--actors", soak_args->actors, "Actor processes")->check(CLI::Range(1, 60));
  soak->add_option("--seconds", soak_args->seconds, "Training time (default 600)")
      ->check(CLI::Range(1.0, 86400.0));
  soak->add_option("--sample-period", soak_args->sample_period_s, "Seconds between samples")
      ->check(CLI::Range(0.1, 3600.0));
  soak->add_option("--json", soak_args->json_path, "Also write the figures as JSON");
#endif
  return [=]() -> int {
    if (sim->parsed()) return run_bench_sim(*json, *seconds);
    if (planners->parsed()) return run_bench_planners(*planners_args);
    if (transport->parsed()) return run_bench_transport(*transport_args);
#ifdef GRAPHPROX_WITH_TORCH
    if (model->parsed()) return run_bench_model(*model_args);
    if (learner->parsed()) return run_bench_learner(*learner_args);
    if (flood->parsed()) return run_bench_flood(*flood_args);
    if (soak->parsed()) return run_bench_soak(*soak_args);
#endif
    return 2;
  };
}

}  // namespace gp::cli
