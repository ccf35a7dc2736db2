#pragma once
// The learning-rate schedule of ppo.lr_schedule: constant, or linear decay
// from learning_rate to 0 at env_step_budget environment steps.

#include <algorithm>
#include <cstdint>

#include "config/training_config.h"

namespace gp {

inline double scheduled_learning_rate(const PpoConfig& c, uint64_t env_steps) {
  if (c.lr_schedule == LrSchedule::kConstant || c.env_step_budget == 0) return c.learning_rate;
  const double done = static_cast<double>(env_steps) / static_cast<double>(c.env_step_budget);
  return c.learning_rate * std::max(0.0, 1.0 - done);
}

}  // namespace gp
