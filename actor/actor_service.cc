#include "actor/actor_service.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <thread>

#include "actor/rollout_worker.h"
#include "config/run_config.h"
#include "model/policy_weights.h"
#include "transport/dds_error.h"
#include "transport/dds_node.h"
#include "transport/drop_reason.h"
#include "transport/stop_signals.h"
#include "util/clock.h"
#include "util/machine.h"
#include "util/process_memory.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kWaitNoteS = 5.0;  // how often a waiting actor says what it waits for

// What a waiting actor waits for, in words a user can act on.
std::string waiting_note(graphprox::proto::ActorRunState state, const RunSetup& setup,
                         const transport::DdsNode& node) {
  const std::string where = "run '" + setup.run_id + "', DDS domain " +
                            std::to_string(setup.transport.domain_id) + ", partition " +
                            node.partition();
  if (state == graphprox::proto::waiting_for_weights)
    return "waiting for the learner's first weights (" + where +
           "): is graphprox-learner running with this run id, domain and partition?";
  return "holding weights but no learner reads trajectories (" + where +
         "): waiting for the learner to come back";
}

}  // namespace

int run_actor(const ActorOptions& o) {
  RunSetup setup = load_training_config(o.config_path);
  transport::apply_environment_overrides(setup.transport);
  transport::install_stop_signals();
  RolloutWorker worker(setup, o.actor_id, setup.model.features);

  transport::DdsNode node(setup.run_id, "actor-" + std::to_string(o.actor_id), setup.transport);
  transport::WeightsReader weights = node.reader<graphprox::proto::PolicyWeights>();
  transport::ControlReader control = node.reader<graphprox::proto::Control>();
  transport::TrajectoryWriter chunks = node.writer<graphprox::proto::TrajectoryChunk>();
  transport::HeartbeatWriter heartbeat = node.writer<graphprox::proto::Heartbeat>();
  spdlog::info("actor {} of run '{}': {} envs x {} robots, chunks of {} steps", o.actor_id,
               setup.run_id, setup.actor.envs, setup.robots, setup.actor.chunk_steps);

  const Clock::time_point start = Clock::now();
  Clock::time_point last_beat = start - std::chrono::hours(1);
  uint64_t sent = 0, send_failures = 0;
  DropCounts rejected;  // weights refused after parsing, by reason
  double first_weights_s = 0.0;
  uint64_t steps_at_beat = 0;
  double idle_s = 0.0, idle_at_beat = 0.0;  // time not collecting (waiting)
  uint64_t collect_version = 0;
  int collects_at_version = 0;
  graphprox::proto::ActorRunState state = graphprox::proto::waiting_for_weights;
  std::string stop_reason;
  Clock::time_point waiting_since = start, last_wait_note = start;

  // Sent between collects and, through the worker's step hook, between the
  // steps of one (a collect can outlast the learner's actor timeout).
  const auto beat_if_due = [&] {
    if (seconds_since(last_beat) < setup.transport.heartbeat_period_s) return;
    const double dt = seconds_since(last_beat);
    graphprox::proto::Heartbeat h;
    h.set_actor_id(o.actor_id);
    h.set_host(host_name());
    h.set_pid(static_cast<uint32_t>(getpid()));
    h.set_policy_version(worker.has_policy() ? worker.policy_version() : 0);
    h.set_envs(static_cast<uint32_t>(setup.actor.envs));
    h.set_env_steps(worker.env_steps());
    h.set_env_steps_per_s(dt < 1e6 ? static_cast<double>(worker.env_steps() - steps_at_beat) / dt
                                   : 0.0);
    h.set_chunks_sent(sent);
    h.set_uptime_s(seconds_since(start));
    h.set_state(state);
    h.set_first_weights_s(first_weights_s);
    h.set_density_bound(worker.density_bound());
    h.set_idle_share(dt < 1e6 && dt > 0 ? std::min(1.0, (idle_s - idle_at_beat) / dt) : 0.0);
    h.set_idle_s(idle_s);
    rejected.add_to(*h.mutable_dropped());
    add_transport_drops(node.counters(), *h.mutable_dropped());
    heartbeat.write(h);
    last_beat = Clock::now();
    steps_at_beat = worker.env_steps();
    idle_at_beat = idle_s;
  };
  worker.set_step_hook(beat_if_due);

  while (!transport::stop_requested()) {
    const Clock::time_point iteration = Clock::now();
    if (o.max_wall_s > 0 && seconds_since(start) >= o.max_wall_s) {
      stop_reason = "wall-time limit";
      break;
    }
    if (auto c = control.take(0.0)) {
      if (c->message.command() == graphprox::proto::Control::COMMAND_STOP) {
        stop_reason = "stop from the learner: " + c->message.reason();
        break;
      }
    }
    // The last valid weights waiting (each is checked, so a bad sample never
    // hides behind a good one). Any version other than the one held is
    // taken: a learner resumed from a checkpoint publishes an older version
    // than its crashed predecessor did. The version held arriving again means
    // a learner resumed at it, without the chunks already sent for it to its
    // predecessor: collect for it afresh.
    std::optional<LoadedModel> newest;
    uint64_t newest_version = 0;
    for (auto w = weights.take(worker.has_policy() ? 0.0 : 0.1); w; w = weights.take(0.0)) {
      const uint64_t version = w->message.version();
      if (worker.has_policy() && version == worker.policy_version()) {
        if (collects_at_version > 0)
          spdlog::info("actor {}: a learner resumed at version {}, the one held", o.actor_id,
                       version);
        collects_at_version = 0;
        continue;
      }
      try {
        if (weights_spec(w->message) != setup.model) {
          rejected.add(DropReason::kWeightsModel);
          spdlog::error("actor {}: rejected weights version {}: the learner trains another model",
                        o.actor_id, version);
          continue;
        }
        newest = model_from_weights(w->message, setup.model);
        newest_version = version;
      } catch (const std::exception& e) {  // WeightsError, or anything LibTorch refused
        rejected.add(DropReason::kWeightsInvalid);
        spdlog::error("actor {}: rejected weights version {}: {}", o.actor_id, version, e.what());
      }
    }
    if (newest) {
      if (worker.has_policy() && newest_version < worker.policy_version()) {
        spdlog::warn("actor {}: the learner went back from version {} to {} (resumed)", o.actor_id,
                     worker.policy_version(), newest_version);
      }
      worker.set_policy(newest->net, newest_version);
      if (first_weights_s == 0.0) first_weights_s = std::max(process_age_s(), 1e-3);
      spdlog::debug("actor {}: policy version {}", o.actor_id, newest_version);
    }
    const bool learner_present = chunks.matched_readers() > 0;
    if (worker.has_policy() && worker.policy_version() != collect_version) {
      collect_version = worker.policy_version();
      collects_at_version = 0;
    }
    state = !worker.has_policy() ? graphprox::proto::waiting_for_weights
            : !learner_present   ? graphprox::proto::waiting_for_learner
            : collects_at_version >= setup.actor.collects_per_version
                ? graphprox::proto::waiting_for_update
                : graphprox::proto::running;

    beat_if_due();
    if (state == graphprox::proto::waiting_for_weights ||
        state == graphprox::proto::waiting_for_learner) {
      if (seconds_since(last_wait_note) >= kWaitNoteS) {
        spdlog::info("actor {}: {:.0f} s {}", o.actor_id, seconds_since(waiting_since),
                     waiting_note(state, setup, node));
        last_wait_note = Clock::now();
      }
    } else {
      waiting_since = last_wait_note = Clock::now();
    }
    if (state != graphprox::proto::running) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      idle_s += seconds_since(iteration);  // the whole turn, the wait for weights included
      continue;
    }
    ++collects_at_version;
    for (const auto& chunk : worker.collect()) {
      try {
        chunks.write(chunk);
        ++sent;
      } catch (const transport::TransportError& e) {
        ++send_failures;  // the learner is gone or overloaded; the chunk is lost
        spdlog::warn("actor {}: chunk not sent: {}", o.actor_id, e.what());
        break;
      }
    }
  }
  if (stop_reason.empty()) stop_reason = "signal " + std::to_string(transport::stop_signal());
  const uint64_t rejected_weights =
      rejected.get(DropReason::kWeightsModel) + rejected.get(DropReason::kWeightsInvalid);
  spdlog::info("actor {} stops ({}): {} chunks sent, {} lost, {} weights rejected", o.actor_id,
               stop_reason, sent, send_failures, rejected_weights);
  chunks.wait_for_acks(2.0);
  node.shutdown();
  return 0;
}

}  // namespace gp
