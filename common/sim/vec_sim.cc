#include "sim/vec_sim.h"

#include <stdexcept>

namespace gp {

VecSim::VecSim(std::shared_ptr<const GridMap> map, SimConfig config,
               std::unique_ptr<TaskSource> tasks, int num_envs, uint64_t seed, bool auto_reset)
    : tasks_(std::move(tasks)), n_(tasks_->num_robots()), auto_reset_(auto_reset) {
  if (num_envs < 1) throw std::invalid_argument("VecSim: need at least 1 environment");
  envs_.reserve(num_envs);
  for (int k = 0; k < num_envs; ++k) envs_.emplace_back(map, config, n_, derive_seed(seed, k));
  ended_.assign(num_envs, 0);
  finished_.reserve(num_envs);
  task_.starts.reserve(n_);
  task_.goals.reserve(n_);
}

void VecSim::reset() {
  for (int k = 0; k < num_envs(); ++k) reset_env(k);
}

void VecSim::reset_env(int k) {
  const uint64_t episode = next_episode_++;
  tasks_->make(episode, task_);
  envs_[k].reset(task_, episode);
}

void VecSim::step(const uint8_t* actions) {
  finished_.clear();
  for (int k = 0; k < num_envs(); ++k) {
    ended_[k] = 0;
    WarehouseSim& env = envs_[k];
    if (env.over()) continue;
    env.step(actions + static_cast<size_t>(k) * n_);
    if (env.over()) {
      ended_[k] = 1;
      finished_.push_back(env.metrics());
      if (auto_reset_) reset_env(k);
    }
  }
}

void VecSim::action_masks(uint8_t* out) const {
  for (int k = 0; k < num_envs(); ++k) {
    envs_[k].action_mask(out + static_cast<size_t>(k) * n_ * kNumActions);
  }
}

}  // namespace gp
