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
// Data-parallel ranks (ranks.world_size > 1, learner/learner_ranks.h): every
// rank receives the chunks and trains its share (chunk_rank); each update is
// one collective PPO step over the union of the ranks' batches. Rank 0 alone
// publishes weights and statuses (with the ranks and their counts), writes
// the run folder and the checkpoints and stops the actors; the others take
// rank 0's starting state and report to it after every update
// (learner/rank_exchange.h). The ranks agree before every batch whether the
// run goes on, so a signal to any rank ends them all; a lost rank makes the
// others' collectives fail, and rank 0 then ends with a checkpoint and the
// policy. A resumed run may have another world size.
//
// Every dropped chunk is counted by reason in Status.dropped, once, by the
// part that drops it (transport/drop_reason.h): the transport's receive
// checks, the validator's reasons and future (ChunkIngest), queue_full and
// at_shutdown (IngestQueue), stale (TrainingLoop), so the final status has
// chunks_received = chunks_trained + the non-transport drops.

#include <cstdint>
#include <string>

#include "learner/learner_ranks.h"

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
  RankOptions ranks;             // one learner by default
};

// Runs until an end condition; returns the process exit status. Throws
// InputError for a bad config, run dir or checkpoint.
int run_learner(const LearnerOptions& options);

}  // namespace gp
