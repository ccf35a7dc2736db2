// graphprox monitor: the learner's status (and the actors' heartbeats) as
// they arrive on DDS. --once --json prints one status as JSON and exits.

#include <iostream>
#include <map>

#include "cli/commands.h"
#include "config/run_config.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "util/input_error.h"
#include "util/proto_json.h"

namespace gp::cli {
namespace {

struct MonitorArgs {
  std::string config, run_id = "graphprox";
  bool once = false, json = false;
  double timeout_s = 30.0;
};

void print_status(const graphprox::proto::Status& s, bool json) {
  if (json) {
    std::cout << proto_to_json_line(s) << std::endl;
    return;
  }
  std::printf(
      "[%7.0fs] %-8s v%llu updates %llu env steps %llu | success %.1f%% all %.1f%% makespan "
      "%.1f collisions %.2f path %.1f return %.3f (%llu episodes) | %.0f samples/s lag "
      "%.1f/%.1f/%.1f | pi %.4f v %.4f H %.3f kl %.4f clip %.3f ev %.3f | actors %u (%u lost)\n",
      s.wall_s(), s.phase().c_str(), static_cast<unsigned long long>(s.policy_version()),
      static_cast<unsigned long long>(s.updates()), static_cast<unsigned long long>(s.env_steps()),
      s.success_rate(), s.all_success_rate(), s.makespan(), s.collisions(), s.avg_path_length(),
      s.episode_return(), static_cast<unsigned long long>(s.episodes()), s.samples_per_s(),
      s.lag_min(), s.lag_mean(), s.lag_max(), s.policy_loss(), s.value_loss(), s.entropy(),
      s.approx_kl(), s.clip_fraction(), s.explained_variance(), s.actors_alive(), s.actors_lost());
  std::fflush(stdout);
}

int run_monitor(const MonitorArgs& a, const CLI::App& cmd) {
  transport::TransportSettings settings;
  std::string run_id = a.run_id;
  if (!a.config.empty()) {
    const RunSetup setup = load_run_config(a.config);
    settings = setup.transport;
    if (!cmd.count("--run-id")) run_id = setup.run_id;
  }
  transport::apply_domain_override(settings);
  transport::install_stop_signals();
  transport::DdsNode node(run_id, "monitor", settings);
  transport::StatusReader status = node.reader<graphprox::proto::Status>();
  transport::HeartbeatReader beats = node.reader<graphprox::proto::Heartbeat>();
  std::map<uint32_t, graphprox::proto::Heartbeat> actors;
  double waited = 0.0;
  while (!transport::stop_requested()) {
    auto s = status.take(0.2);
    for (auto& h : beats.take_all(256, 0.0)) actors[h.message.actor_id()] = h.message;
    if (!s) {
      waited += 0.2;
      if (a.once && waited >= a.timeout_s) {
        std::cerr << "error: no status from run '" << run_id << "' on DDS domain "
                  << settings.domain_id << " within " << a.timeout_s << " s\n";
        node.shutdown();
        return 1;
      }
      continue;
    }
    waited = 0.0;
    print_status(s->message, a.json);
    if (!a.json) {
      // The learner's view of every actor (lost ones too), with what each
      // actor's own heartbeat says it refused.
      for (const auto& actor : s->message.actors()) {
        std::string refused;
        const auto h = actors.find(actor.actor_id());
        if (h != actors.end())
          for (const auto& [reason, n] : h->second.dropped())
            refused += " " + reason + "=" + std::to_string(n);
        std::printf(
            "           actor %u pid %u on %s: %s, v%llu, %.0f env steps/s, %llu chunks, %u "
            "restarts%s%s\n",
            actor.actor_id(), actor.pid(), actor.host().c_str(), actor.state().c_str(),
            static_cast<unsigned long long>(actor.policy_version()), actor.env_steps_per_s(),
            static_cast<unsigned long long>(actor.chunks_sent()), actor.restarts(),
            refused.empty() ? "" : ", refused", refused.c_str());
      }
      if (!s->message.dropped().empty()) {
        std::printf("           dropped:");
        for (const auto& [reason, n] : std::map<std::string, uint64_t>(s->message.dropped().begin(),
                                                                       s->message.dropped().end()))
          std::printf(" %s=%llu", reason.c_str(), static_cast<unsigned long long>(n));
        std::printf("\n");
      }
    }
    if (a.once || s->message.finished()) break;
  }
  node.shutdown();
  return 0;
}

}  // namespace

Action add_monitor_command(CLI::App& app) {
  auto args = std::make_shared<MonitorArgs>();
  CLI::App* cmd = app.add_subcommand("monitor", "Show a run's status and actors live");
  cmd->add_option("--config", args->config, "Run configuration (run id and DDS settings)");
  cmd->add_option("--run-id", args->run_id, "Run id (default: the config's, else graphprox)");
  cmd->add_flag("--once", args->once, "Print one status and exit");
  cmd->add_flag("--json", args->json, "Status as JSON lines");
  cmd->add_option("--timeout", args->timeout_s, "With --once: seconds to wait for a status")
      ->check(CLI::PositiveNumber);
  return [args, cmd] { return run_monitor(*args, *cmd); };
}

}  // namespace gp::cli
