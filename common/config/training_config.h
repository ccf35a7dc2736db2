#pragma once
// Training settings as plain data; the defaults here are the documented
// defaults of the config fields in proto/config.proto (ppo.*, actor.*).
// The learner's PPO (learner/ppo_trainer.h) and the actor's rollout worker
// (actor/rollout_worker.h) read them; no LibTorch here.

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

struct ActorConfig {
  int envs = 8;          // K
  int chunk_steps = 64;  // T
  int collects_per_version = 1;
};

}  // namespace gp
