#pragma once
// A shard of environments stepped together: what an actor runs. Environment
// k is seeded with derive_seed(seed, k) and episodes take task indices from
// one counter in reset order, so a shard replays exactly from its seed.
// step() allocates nothing.

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/warehouse_sim.h"

namespace gp {

class VecSim {
 public:
  // With auto_reset, an environment whose episode ends is reset with its next
  // task inside the same step() call; without it, it stays over (and is not
  // stepped) until reset_env().
  VecSim(std::shared_ptr<const GridMap> map, SimConfig config, std::unique_ptr<TaskSource> tasks,
         int num_envs, uint64_t seed, bool auto_reset = true);

  int num_envs() const { return static_cast<int>(envs_.size()); }
  int num_robots() const { return n_; }

  // Starts a fresh episode in every environment.
  void reset();
  void reset_env(int k);

  // actions: num_envs * num_robots values, environment-major.
  void step(const uint8_t* actions);

  // num_envs * num_robots * kNumActions flags, environment-major.
  void action_masks(uint8_t* out) const;

  const WarehouseSim& env(int k) const { return envs_[k]; }
  // 1 for each environment whose episode ended in the last step.
  const uint8_t* ended() const { return ended_.data(); }
  // Metrics of the episodes that ended in the last step.
  const std::vector<EpisodeMetrics>& finished() const { return finished_; }
  uint64_t episodes_started() const { return next_episode_; }

 private:
  std::unique_ptr<TaskSource> tasks_;
  int n_;
  bool auto_reset_;
  std::vector<WarehouseSim> envs_;
  std::vector<uint8_t> ended_;
  std::vector<EpisodeMetrics> finished_;
  Task task_;
  uint64_t next_episode_ = 0;
};

}  // namespace gp
