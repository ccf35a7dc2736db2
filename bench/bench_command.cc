// graphprox bench: throughput figures. Prints, asserts nothing.

#include "bench/bench_command.h"

#include <memory>

#include "bench/bench_planners.h"
#include "bench/bench_sim.h"
#include "bench/bench_transport.h"
#ifdef GRAPHPROX_WITH_TORCH
#include "bench/bench_learner.h"
#include "bench/bench_lifelong.h"
#include "bench/bench_model.h"
#include "bench/bench_service.h"
#endif

namespace gp::bench {
#ifdef GRAPHPROX_WITH_TORCH
namespace {

// --config of the service benchmarks.
void add_config_option(CLI::App* cmd, std::string& config) {
  cmd->add_option("--config", config, "Run config; default configs/warehouse40-30.textproto");
}

// The synthetic actor child's options (bench learner and flood start it).
void add_publisher_options(CLI::App* cmd, bool& publish, PublisherArgs& p) {
  cmd->add_flag("--publish", publish)->group("");
  cmd->add_option("--chunks", p.chunks_file)->group("");
  cmd->add_option("--run-id", p.run_id)->group("");
  cmd->add_option("--domain", p.domain_id)->group("");
  cmd->add_option("--actor-id", p.actor_id)->group("");
}

}  // namespace
#endif

cli::Action add_bench_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("bench", cli::kBenchSummary);
  cmd->require_subcommand(1);
  auto json = std::make_shared<bool>(false);
  auto seconds = std::make_shared<double>(3.0);
  CLI::App* sim =
      cmd->add_subcommand("sim", "Random-walk simulator stepping, agent-steps per second");
  sim->add_flag("--json", *json, "Print JSON");
  sim->add_option("--seconds", *seconds, "Measuring time per case")->check(CLI::Range(0.1, 600.0));
  auto planners_args = std::make_shared<BenchPlannersArgs>();
  CLI::App* planners = cmd->add_subcommand(
      "planners",
      "CBS success and solve time on 40x40 warehouses; PIBT ms per step; LaCAM solve time on "
      "the MovingAI warehouse");
  planners->add_option("--cbs-robots", planners_args->cbs_robots, "Robot counts for CBS")
      ->delimiter(',');
  planners->add_option("--pibt-robots", planners_args->pibt_robots, "Robot counts for PIBT")
      ->delimiter(',');
  planners->add_option("--lacam-robots", planners_args->lacam_robots, "Robot counts for LaCAM")
      ->delimiter(',')
      ->check(CLI::Range(1, 5000));
  planners
      ->add_option("--lacam-rules", planners_args->lacam_rules,
                   "Goal rules for LaCAM: standard, stay or both")
      ->delimiter(',')
      ->check(CLI::IsMember({"standard", "stay"}));
  planners->add_option("--instances", planners_args->instances, "Instances per robot count")
      ->check(CLI::Range(1, 1000));
  planners
      ->add_option("--time-limit", planners_args->time_limit_s,
                   "CBS and LaCAM limit per instance, s")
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
  model->add_flag("--profile", model_args->profile,
                  "Also print where the training step's time goes, by LibTorch operator");
  auto lifelong_args = std::make_shared<BenchLifelongArgs>();
  CLI::App* lifelong = cmd->add_subcommand(
      "lifelong", "PIBT and a learned policy in lifelong mode on a large warehouse: ms per step");
  lifelong->add_option("--map", lifelong_args->map,
                       "MovingAI .map; default the Robot Runners warehouse (500x140)");
  lifelong->add_option("--robots", lifelong_args->robots, "Robot counts, comma separated")
      ->delimiter(',')
      ->check(CLI::Range(1, 1000000));
  lifelong->add_option("--steps", lifelong_args->steps, "Steps per run")
      ->check(CLI::Range(1, 100000));
  lifelong
      ->add_option("--policy", lifelong_args->policy,
                   "GraphProx policy file for the learned rows (none: PIBT only)")
      ->check(CLI::ExistingFile);
  lifelong->add_option("--threads", lifelong_args->threads, "Intra-op threads (LibTorch)")
      ->check(CLI::Range(1, 256));
  lifelong->add_option("--json", lifelong_args->json_path, "Also write the figures as JSON");
  auto learner_args = std::make_shared<BenchLearnerArgs>();
  CLI::App* learner = cmd->add_subcommand(
      "learner",
      "PPO update and rollout rates, chunk ingest vs raw DDS, end-to-end training with N actors");
  add_config_option(learner, learner_args->config);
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
      ->add_option("--compare-actors", learner_args->compare_actors,
                   "Actors of the asynchronous and learner-ranks end-to-end runs (0 skips them)")
      ->check(CLI::Range(0, 64));
  learner
      ->add_option("--learners", learner_args->learners,
                   "Learner ranks of the ranks phase and runs (default 2; 1 skips them)")
      ->check(CLI::Range(1, 16));
  learner
      ->add_option("--net-latency-us", learner_args->net_latency_us,
                   "Projection: the network's latency per message, microseconds (default 30)")
      ->check(CLI::PositiveNumber);
  learner
      ->add_option("--net-gbit", learner_args->net_gbit,
                   "Projection: the network's bandwidth, Gbit/s (default 10)")
      ->check(CLI::PositiveNumber);
  learner
      ->add_option("--e2e-seconds", learner_args->e2e_seconds,
                   "Wall time of each end-to-end run (0 skips them)")
      ->check(CLI::Range(0.0, 86400.0));
  learner->add_option("--json", learner_args->json_path, "Also write the figures as JSON");
  // The publisher child process (started by the command itself).
  add_publisher_options(learner, learner_args->publish, learner_args->publisher);
  learner->add_option("--rank-child", learner_args->rank_child)->group("");
  learner->add_option("--rendezvous", learner_args->rendezvous)->group("");

  auto flood_args = std::make_shared<BenchFloodArgs>();
  CLI::App* flood = cmd->add_subcommand(
      "flood", "A learner flooded by synthetic actors: peak memory and drop accounting");
  add_config_option(flood, flood_args->config);
  flood->add_option("--publishers", flood_args->publishers, "Synthetic actor processes")
      ->check(CLI::Range(1, 60));
  flood->add_option("--seconds", flood_args->seconds, "How long they publish")
      ->check(CLI::Range(0.1, 3600.0));
  flood->add_option("--json", flood_args->json_path, "Also write the figures as JSON");
  add_publisher_options(flood, flood_args->publish, flood_args->publisher);

  auto soak_args = std::make_shared<BenchSoakArgs>();
  CLI::App* soak = cmd->add_subcommand(
      "soak", "A learner and N actors training: every process's resident memory over time");
  add_config_option(soak, soak_args->config);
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
    if (lifelong->parsed()) return run_bench_lifelong(*lifelong_args);
    if (flood->parsed()) return run_bench_flood(*flood_args);
    if (soak->parsed()) return run_bench_soak(*soak_args);
#endif
    return 2;
  };
}

}  // namespace gp::bench
