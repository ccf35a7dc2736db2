#pragma once
// Multi-agent PPO (MAPPO, Yu et al. 2022) on batches of trajectory chunks.
// Every robot is one agent sharing the policy; its advantage comes from its
// own rewards and its own value (per-robot critic output).
//
// One update:
//  1. prepare: featurise every scene of the batch and evaluate the learner's
//     critic on it (no grad), so GAE, bootstraps (chunk ends, time-limit
//     ends) and value clipping all use the learner's current critic and value
//     normaliser - consistent even when chunks lag behind the learner's
//     policy. GAE(gamma, lambda) per robot (learner/gae.h); the ValueNorm
//     statistics then take in the new returns.
//  2. optimise: `epochs` passes, each over `minibatches` shuffled minibatches
//     of transitions (a transition is one scene with all its robots);
//     advantages normalised per minibatch over the robots that acted.
//     loss = clipped surrogate + value_coef * value loss - entropy_coef *
//     entropy, each a mean over the robots that acted (done robots are masked
//     out); value loss = 0.5 * max((v - R)^2, (v_clipped - R)^2) in
//     normalised units (value_clip = 0: plain squared error). Adam, global
//     gradient-norm clipping, learning rate from the schedule at the env
//     steps trained so far.
//  3. imitation (set_imitation with an expert): the loss gains
//     loss_coef * cross-entropy of the policy towards the expert's action,
//     over the acting robots the chunks labelled (with expert pp, PIBT's
//     labels weigh imitation.pibt_loss_coef instead), and the surrogate is
//     weighted by imitation.ppo_coef (0: imitation only; the critic still
//     learns the behaviour's values, ready for PPO to start from).
//
// Data-parallel ranks (set_reducer): every rank updates on its own batch and
// the losses are those of the union of the ranks' batches - counts,
// advantage normalisation and the value normaliser's statistics are summed
// over the ranks, and gradients are summed before clipping - so every rank
// takes the same steps. Minibatch q of the union is the union of the ranks'
// minibatches q; each rank makes min(minibatches, the most transitions any
// rank has) of them, some possibly empty. update() and evaluate() are then
// collective calls.
//
// Chunks may come from many floors with different robot counts (training
// floors): scenes are featurised per floor (a featuriser per floor of the
// batch) and a minibatch runs one forward pass per floor and robot count.
//
// The model's value output is in normalised units when ppo.value_norm is on
// (actors ship it as is; the learner recomputes what it needs).
//
// Process set-up for speed: configure_torch_runtime() (model/torch_runtime.h:
// one LibTorch and one BLAS thread, the malloc thresholds).

#include <torch/torch.h>

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "config/training_config.h"
#include "features/featuriser.h"
#include "learner/rank_reducer.h"
#include "learner/rollout_batch.h"
#include "learner/value_norm.h"
#include "model/actor_critic.h"
#include "util/rng.h"

namespace gp {

// Means over the minibatches of the last epoch (grad_norm: before clipping).
struct PpoStats {
  double policy_loss = 0.0;  // clipped surrogate, to minimise
  double value_loss = 0.0;
  double entropy = 0.0;
  double approx_kl = 0.0;  // E[(r - 1) - log r], r the probability ratio
  double clip_fraction = 0.0;
  double explained_variance = 0.0;  // of the returns by the values before the update
  double grad_norm = 0.0;
  double learning_rate = 0.0;
  int64_t samples = 0;  // robot transitions that acted
  // Imitation: cross-entropy towards the expert's actions and the share of
  // acting robots whose most likely action is the expert's.
  double imitation_loss = 0.0;
  double expert_agreement = 0.0;
  int64_t transitions = 0;  // trained by update(), summed over the ranks
};

// Where the last update's wall time went, in seconds: featurising the scenes
// (prepare and minibatches), the network's forward passes (prepare's
// no-grad critic pass apart), the losses, backward, gradient clipping with
// the optimiser step, and GAE.
struct PpoTiming {
  double featurise_s = 0, prepare_forward_s = 0, gae_s = 0, forward_s = 0, loss_s = 0,
         backward_s = 0, optimiser_s = 0;
  // With ranks: the time inside their collectives, already counted in the
  // phases above (gradients in optimiser_s, statistics in loss_s and gae_s).
  double allreduce_s = 0;
  double total_s() const {
    return featurise_s + prepare_forward_s + gae_s + forward_s + loss_s + backward_s + optimiser_s;
  }
};

// A batch with its advantages fixed, [transition * N + robot]; returns and
// old values in reward units.
struct PreparedBatch {
  const RolloutBatch* batch = nullptr;
  std::vector<float> advantages, returns, old_values;
  double explained_variance = 0.0;
};

class PpoTrainer {
 public:
  // `model` is trained in place; `map` and `features` must be the actors'.
  PpoTrainer(ActorCritic model, std::shared_ptr<const GridMap> map, const PpoConfig& config,
             uint64_t seed, FeatureSpec features = {});

  void set_imitation(const ImitationConfig& imitation) { imitation_ = imitation; }
  // Trains as one of the ranks `reducer` joins (null: alone); it must
  // outlive the trainer's updates.
  void set_reducer(RankReducer* reducer) { reducer_ = reducer; }
  bool distributed() const { return reducer_ != nullptr; }

  // prepare + optimise, then counts the transitions (of every rank) as env
  // steps; without any, nothing happens (stats.transitions = 0).
  PpoStats update(const RolloutBatch& batch);

  PreparedBatch prepare(const RolloutBatch& batch);
  PpoStats optimise(const PreparedBatch& prepared);
  // The losses on the whole batch as one minibatch, without a step.
  PpoStats evaluate(const PreparedBatch& prepared);

  const ActorCritic& model() const { return model_; }
  const PpoConfig& config() const { return config_; }
  const ValueNorm& value_norm() const { return value_norm_; }
  ValueNorm& mutable_value_norm() { return value_norm_; }  // on resume
  uint64_t env_steps() const { return env_steps_; }
  void set_env_steps(uint64_t steps) { env_steps_ = steps; }  // on resume
  double learning_rate() const;
  torch::optim::Adam& optimizer() { return optimizer_; }
  Rng& rng() { return rng_; }  // the minibatch shuffle; saved in checkpoints
  // Of the last update() (or of prepare + optimise since the last update).
  const PpoTiming& timing() const { return timing_; }

 private:
  struct Losses {
    torch::Tensor total, policy, value, entropy, approx_kl, clip_fraction, imitation, agreement;
  };
  Losses losses(const PreparedBatch& p, const std::vector<int32_t>& transitions);
  // Scenes that share one floor and robot count, featurised into `features`
  // (which must outlive the backward pass of the result).
  // `moves` ([count, N], the transitions' actions) is what a ranked network
  // reads as the robots' chosen moves; value-only passes leave it out.
  ModelOutput forward_scenes(const RolloutBatch& b, const int32_t* scenes, int count,
                             FeatureBatch& features, int64_t* moves = nullptr);
  Featuriser& featuriser_for(const RolloutBatch& b, int floor);
  void forget_other_floors(const RolloutBatch& b);
  float to_model_units(float v) const;
  float from_model_units(float v) const;

  ActorCritic model_;
  PpoConfig config_;
  FeatureSpec features_spec_;
  ImitationConfig imitation_;
  RankReducer* reducer_ = nullptr;
  Featuriser featuriser_;  // the run's map
  std::unordered_map<const GridMap*, std::unique_ptr<Featuriser>> floor_featurisers_;
  FeatureBatch features_;
  std::vector<FeatureBatch> group_features_;  // one per forward pass of a minibatch
  std::vector<SceneView> views_;
  torch::optim::Adam optimizer_;
  ValueNorm value_norm_;
  Rng rng_;
  uint64_t env_steps_ = 0;
  PpoTiming timing_;
};

}  // namespace gp
