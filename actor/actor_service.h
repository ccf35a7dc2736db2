#pragma once
// graphprox-actor: a shard of simulators driven by the newest policy the
// learner broadcast, publishing trajectory chunks.
//
//   weights (transient-local): taken whenever a newer version arrives; a late
//     or restarted actor gets the current policy at once
//   trajectory: every collect() of the RolloutWorker, K chunks of T steps;
//     at most actor.collects_per_version collects per policy version, then it
//     waits for the learner's next update
//   heartbeat: every transport.heartbeat_period_s
//   control: STOP ends the actor (exit 0); so does SIGINT/SIGTERM
//
// Without a learner (no matched trajectory reader) the actor keeps its
// weights and waits, heartbeating, and resumes when a learner is back.

#include <cstdint>
#include <string>

namespace gp {

struct ActorOptions {
  std::string config_path;
  uint32_t actor_id = 0;
  double max_wall_s = 0.0;  // 0 = until told to stop
};

int run_actor(const ActorOptions& options);

}  // namespace gp
