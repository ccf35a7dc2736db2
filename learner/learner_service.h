#pragma once
// graphprox-learner: receives trajectory chunks over DDS, trains the policy
// with PPO and broadcasts every new version.
//
//   receive thread  trajectory + heartbeat readers -> ChunkValidator ->
//                   IngestQueue (bounded, drops the oldest when full)
//   main thread     batches of ppo.batch_chunks chunks (fewer when no more
//                   arrive for 0.5 s: the actors wait for this update) -> lag filter
//                   (ppo.max_policy_lag) -> PpoTrainer::update -> weights
//                   (version + 1); status every second, the same line in
//                   <run dir>/metrics.jsonl; checkpoints every
//                   checkpoint_period_s; at the end (env-step budget, target
//                   success, or SIGINT/SIGTERM) a final checkpoint, the
//                   exported policy <run dir>/policy.pt, STOP to the actors.
//
// Every dropped chunk is counted by reason in Status.dropped, once, by the
// part that drops it (transport/drop_reason.h): the transport's receive
// checks, the validator's reasons and future (ChunkIngest), queue_full and
// at_shutdown (IngestQueue), stale (TrainingLoop), so the final status has
// chunks_received = chunks_trained + the non-transport drops.

#include <cstdint>
#include <string>

namespace gp {

struct LearnerOptions {
  std::string config_path;
  std::string run_dir;
  bool resume = false;
  // A new run whose network starts from this exported policy's weights (the
  // features may differ, the network must be the config's); the optimiser,
  // value normaliser and counters start fresh. Not with resume.
  std::string init_policy;
  double status_period_s = 1.0;
  double checkpoint_period_s = 60.0;
  int keep_checkpoints = 3;
  // Ends: the env-step budget is ppo.env_step_budget (0 = none).
  double target_success = 0.0;   // rolling success %, 0 = none
  uint64_t min_episodes = 20;    // episodes in the window before the target counts
  double max_wall_s = 0.0;       // 0 = none
  double actor_timeout_s = 5.0;  // an actor without a heartbeat this long is lost
};

// Runs until an end condition; returns the process exit status. Throws
// InputError for a bad config, run dir or checkpoint.
int run_learner(const LearnerOptions& options);

}  // namespace gp
