#pragma once
// Training settings as plain data; the defaults here are the documented
// defaults of the config fields in proto/config.proto (ppo.*, actor.*).
// The learner's PPO (learner/ppo_trainer.h) and the actor's rollout worker
// (actor/rollout_worker.h) read them; no LibTorch here.

#include <array>
#include <cstdint>

namespace gp {

enum class LrSchedule { kConstant, kLinear };

struct PpoConfig {
  double learning_rate = 5e-4;
  LrSchedule lr_schedule = LrSchedule::kConstant;
  uint64_t env_step_budget = 0;  // 0 = none; the linear schedule reaches 0 here
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip = 0.2;
  double value_clip = 0.2;  // 0 = off
  double value_coef = 1.0;
  double entropy_coef = 0.01;
  int epochs = 5;
  int minibatches = 4;
  double max_grad_norm = 10.0;  // 0 = off
  bool value_norm = true;
  double adam_eps = 1e-5;
  int batch_chunks = 16;
  int max_policy_lag = 2;
};

// imitation.* (learner/ppo_trainer.h, actor/rollout_worker.h).
// kPp: prioritised plans label one-shot episodes, PIBT lifelong ones
// (actor/rollout_worker.h).
enum class Expert { kNone, kPibt, kPp };
struct ImitationConfig {
  Expert expert = Expert::kNone;
  double expert_episodes = 0.0;  // DAgger beta: share of episodes the expert drives
  double loss_coef = 1.0;        // cross-entropy weight
  double ppo_coef = 0.0;         // weight of PPO's surrogate beside it (with an expert)
  // Expert pp: the cross-entropy weight of PIBT's labels (lifelong episodes,
  // states no plan was found for); negative: loss_coef.
  double pibt_loss_coef = -1.0;
  // Held robots' labels (features.hold_unsafe_goals) pull this many times
  // their source's weight: they are the few that must back out of the way.
  double held_label_factor = 1.0;
  bool enabled() const { return expert != Expert::kNone; }
  // The weight of a label PIBT gave: loss_coef unless pp set its own.
  double pibt_label_coef() const {
    return expert == Expert::kPp && pibt_loss_coef >= 0.0 ? pibt_loss_coef : loss_coef;
  }
};

// floors.* (floors/episode_floors.h): a new floor, robot count and tasks per
// episode. Family weights in the order of warehouse/floor_families.h.
struct TrainingFloorsConfig {
  std::array<double, 4> family_weights = {1.0, 1.0, 1.0, 1.0};
  int min_size = 16;
  int max_size = 64;
  double min_density = 0.01;
  double max_density = 0.20;
  int max_robots = 256;
  bool curriculum = false;
  double curriculum_start = 0.01;  // floors.curriculum.start (default min_density)
  double curriculum_step = 0.01;
  double curriculum_success = 90.0;  // percent
  int curriculum_window = 50;
  double lifelong_fraction = 0.0;  // floors.lifelong_fraction
};

struct ActorConfig {
  int envs = 8;          // K
  int chunk_steps = 64;  // T
  int collects_per_version = 1;
};

}  // namespace gp
