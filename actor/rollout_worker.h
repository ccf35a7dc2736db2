#pragma once
// The actor's core: a shard of K simulators stepped together by one policy.
// Every collect() runs T steps of all K environments - featurise, batched
// inference without gradients, actions sampled from the masked softmax with
// a seeded generator, one simulator step - and returns K trajectory chunks
// (one per environment) in the compact state form of proto TrajectoryChunk:
// states, actions, behaviour log-probabilities and values, rewards, episode
// ends with the final state (for the learner's bootstrap) and the episode's
// metrics. Environments keep running across chunks; an episode that ends is
// reset at once, so the next state is already the new episode's first.
//
// Policies: set_policy() may be called from any thread; the new weights are
// taken at the start of the next collect(), so every chunk is produced by one
// policy and labelled with its version. The model is used read-only (never
// switched to eval mode), so the learner may share it in-process.
//
// Process set-up that mattered for speed here (measured in DISABLED_Bench):
// torch::set_num_threads(1), and glibc mallopt(M_MMAP_THRESHOLD, 32 MB) with
// mallopt(M_TRIM_THRESHOLD, 256 MB) - without the trim threshold the rollout
// on the 40x40 warehouse ran 12x slower (page faults on every tensor).

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "config.pb.h"
#include "config/run_config.h"
#include "features/featuriser.h"
#include "model/actor_critic.h"
#include "sim/vec_sim.h"
#include "wire.pb.h"

namespace gp {

struct RolloutOptions {
  uint32_t actor_id = 0;
  int num_envs = 8;         // K
  int chunk_steps = 64;     // T
  uint64_t seed = 0;        // drives the simulators and the action sampler
  FeatureSpec features;     // must match the learner's
  uint64_t model_hash = 0;  // stamped on every chunk (TrajectoryChunk.model_hash)
};

class RolloutWorker {
 public:
  // Throws std::invalid_argument for num_envs or chunk_steps below 1.
  RolloutWorker(std::shared_ptr<const GridMap> map, SimConfig sim,
                std::unique_ptr<TaskSource> tasks, RolloutOptions options);
  // Actor `actor_id` of a run: K and T from setup.actor, tasks and seeds
  // derived from setup.seed and the actor id (actors never share tasks).
  RolloutWorker(const RunSetup& setup, uint32_t actor_id, FeatureSpec features = {});

  void set_policy(ActorCritic model, uint64_t version);
  bool has_policy() const;
  // The version the next collect() will use (0 before any policy).
  uint64_t policy_version() const;

  // T steps of every environment; throws std::logic_error without a policy.
  // The chunks stay valid until the next call (their storage is reused).
  const std::vector<graphprox::proto::TrajectoryChunk>& collect();

  const VecSim& sims() const { return sims_; }
  const RolloutOptions& options() const { return options_; }
  uint64_t env_steps() const { return env_steps_; }  // summed over environments
  uint64_t episodes_finished() const { return episodes_; }

 private:
  void take_pending_policy();
  void start_chunks();
  void record_states(int t);
  void infer();
  void record_step(int t);
  void reset_env(int k);

  RolloutOptions options_;
  std::shared_ptr<const GridMap> map_;
  VecSim sims_;
  Featuriser featuriser_;
  FeatureBatch features_;
  at::Generator generator_;
  int k_, n_;

  mutable std::mutex pending_mutex_;
  ActorCritic pending_model_;
  uint64_t pending_version_ = 0;
  ActorCritic model_;
  uint64_t version_ = 0;

  std::vector<graphprox::proto::TrajectoryChunk> chunks_;
  torch::Tensor sampled_;  // int64 [K * N, 1], reused by multinomial_out
  std::vector<uint8_t> actions_;
  std::vector<float> log_probs_, values_;
  std::vector<double> episode_return_;  // per environment, summed over robots
  uint64_t env_steps_ = 0;
  uint64_t episodes_ = 0;
};

}  // namespace gp
