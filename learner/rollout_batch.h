#pragma once
// Validated trajectory chunks gathered for one PPO update, flattened: every
// scene to featurise (the chunk's T + 1 states and the final state of every
// episode that ended inside it) and every transition with the scene it starts
// in and the scene its robots' values bootstrap from. The learner never gets
// tensors; it featurises these scenes with the actors' featuriser.
//
// Chunks may come from different floors with different robot counts
// (training floors): each scene knows its floor and its N, and transition j
// owns the robot entries [robot_begin[j], robot_begin[j + 1]) of the
// per-robot arrays. When every chunk has the same N, entry j * N + i is
// robot i of transition j.
//
// Scenes carry the robots' PIBT priorities when the chunks do (0 otherwise).
//
// Per robot entry:
//   active    the robot was not done before the step (it acted)
//   terminal  no future reward after j: done in the next state, or the
//             episode ended with every robot done (not a time-limit end)
//   expert    the expert's action (imitation), or kNoExpert
//   expert_planned  1 where that action is a prioritised plan's (expert pp)
//   held      1 where the robot was held back from its goal in the state
//             (features.hold_unsafe_goals)
// and per transition: breaks (an episode or the chunk ended at j).
#include <cstdint>
#include <memory>
#include <vector>

#include "features/featuriser.h"
#include "warehouse/grid_map.h"
#include "wire.pb.h"

namespace gp {

class RolloutBatch {
 public:
  static constexpr uint8_t kNoExpert = kNoLabel;

  // `num_robots` > 0: every chunk must have that many robots (a run on one
  // map); 0: any count.
  explicit RolloutBatch(int num_robots = 0) : n_(num_robots) {}

  // Appends a chunk that ChunkValidator accepted. `floor` is the map it was
  // played on, or null for the trainer's own map.
  void add(const graphprox::proto::TrajectoryChunk& chunk,
           std::shared_ptr<const GridMap> floor = nullptr);
  void clear();

  // The robot count every chunk had to have (0: any).
  int num_robots() const { return n_; }
  int num_scenes() const { return static_cast<int>(scene_begin_.size()); }
  int num_transitions() const { return static_cast<int>(state_scene.size()); }
  int num_chunks() const { return chunks_; }
  // Robot transitions whose robot acted (the samples PPO trains on).
  int64_t active_samples() const { return active_samples_; }
  int64_t robot_entries() const { return static_cast<int64_t>(actions.size()); }

  SceneView scene(int s) const;
  int scene_robots(int s) const { return scene_n_[static_cast<size_t>(s)]; }
  // The scene's floor: an index into floors(), or -1 for the trainer's map.
  int scene_floor(int s) const { return scene_floor_[static_cast<size_t>(s)]; }
  const std::vector<std::shared_ptr<const GridMap>>& floors() const { return floors_; }
  int robots_of(int j) const {
    return static_cast<int>(robot_begin[static_cast<size_t>(j) + 1] -
                            robot_begin[static_cast<size_t>(j)]);
  }
  bool has_expert() const { return expert_chunks_ > 0; }

  // Per transition.
  std::vector<int32_t> state_scene, next_scene;
  std::vector<uint8_t> breaks;
  std::vector<uint64_t> policy_version;
  std::vector<int64_t> robot_begin{0};  // J + 1 offsets into the per-robot arrays

  // Per robot entry.
  std::vector<uint8_t> actions, active, terminal, expert, expert_planned, held;
  std::vector<float> log_probs, behaviour_values, rewards;

 private:
  // `priority` may be null (every robot 0), `held_flags` too (none held).
  int add_scene(const int32_t* positions, const int32_t* goals, const uint8_t* done,
                const float* priority, const uint8_t* held_flags, int n, int floor);

  int n_;
  int chunks_ = 0;
  int expert_chunks_ = 0;
  int64_t active_samples_ = 0;
  std::vector<std::shared_ptr<const GridMap>> floors_;
  std::vector<int64_t> scene_begin_;
  std::vector<int32_t> scene_n_, scene_floor_;
  std::vector<int32_t> scene_positions_, scene_goals_;
  std::vector<uint8_t> scene_done_, scene_held_;
  std::vector<float> scene_priority_;
};

}  // namespace gp
