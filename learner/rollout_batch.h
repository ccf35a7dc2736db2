#pragma once
// Validated trajectory chunks gathered for one PPO update, flattened: every
// scene to featurise (the chunk's T + 1 states and the final state of every
// episode that ended inside it) and every transition with the scene it starts
// in and the scene its robots' values bootstrap from. The learner never gets
// tensors; it featurises these scenes with the actors' featuriser.
//
// Per transition j (in chunk order, time ascending) and robot i, [j * N + i]:
//   active    the robot was not done before the step (it acted)
//   terminal  no future reward after j: done in the next state, or the
//             episode ended with every robot done (not a time-limit end)
// and per transition: breaks (an episode or the chunk ended at j).

#include <cstdint>
#include <vector>

#include "features/featuriser.h"
#include "wire.pb.h"

namespace gp {

class RolloutBatch {
 public:
  explicit RolloutBatch(int num_robots) : n_(num_robots) {}

  // Appends a chunk that ChunkValidator accepted (with this batch's robots).
  void add(const graphprox::proto::TrajectoryChunk& chunk);
  void clear();

  int num_robots() const { return n_; }
  int num_scenes() const { return static_cast<int>(scene_positions_.size() / n_); }
  int num_transitions() const { return static_cast<int>(state_scene.size()); }
  int num_chunks() const { return chunks_; }
  // Robot transitions whose robot acted (the samples PPO trains on).
  int64_t active_samples() const { return active_samples_; }

  SceneView scene(int s) const;

  // Per transition.
  std::vector<int32_t> state_scene, next_scene;
  std::vector<uint8_t> breaks;
  std::vector<uint64_t> policy_version;
  // Per transition and robot.
  std::vector<uint8_t> actions, active, terminal;
  std::vector<float> log_probs, behaviour_values, rewards;

 private:
  int add_scene(const int32_t* positions, const int32_t* goals, const uint8_t* done);

  int n_;
  int chunks_ = 0;
  int64_t active_samples_ = 0;
  std::vector<int32_t> scene_positions_, scene_goals_;
  std::vector<uint8_t> scene_done_;
};

}  // namespace gp
