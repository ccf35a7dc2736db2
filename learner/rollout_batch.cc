#include "learner/rollout_batch.h"

#include <stdexcept>

namespace gp {

int RolloutBatch::add_scene(const int32_t* positions, const int32_t* goals, const uint8_t* done) {
  const int s = num_scenes();
  scene_positions_.insert(scene_positions_.end(), positions, positions + n_);
  scene_goals_.insert(scene_goals_.end(), goals, goals + n_);
  scene_done_.insert(scene_done_.end(), done, done + n_);
  return s;
}

SceneView RolloutBatch::scene(int s) const {
  const size_t at = static_cast<size_t>(s) * n_;
  return SceneView{scene_positions_.data() + at, scene_goals_.data() + at, scene_done_.data() + at,
                   n_};
}

void RolloutBatch::clear() {
  chunks_ = 0;
  active_samples_ = 0;
  scene_positions_.clear();
  scene_goals_.clear();
  scene_done_.clear();
  for (auto* v : {&state_scene, &next_scene}) v->clear();
  for (auto* v : {&breaks, &actions, &active, &terminal}) v->clear();
  for (auto* v : {&log_probs, &behaviour_values, &rewards}) v->clear();
  policy_version.clear();
}

void RolloutBatch::add(const graphprox::proto::TrajectoryChunk& c) {
  if (c.num_robots() != static_cast<uint32_t>(n_)) {
    throw std::invalid_argument("RolloutBatch::add: chunk has " + std::to_string(c.num_robots()) +
                                " robots, the batch " + std::to_string(n_));
  }
  const int t_steps = static_cast<int>(c.steps());
  const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
  const auto* acts = reinterpret_cast<const uint8_t*>(c.actions().data());
  const size_t n = static_cast<size_t>(n_);
  const int first = num_scenes();
  for (int t = 0; t <= t_steps; ++t) {
    add_scene(c.positions().data() + t * n, c.goals().data() + t * n, done + t * n);
  }
  int e = 0;  // next episode end
  for (int t = 0; t < t_steps; ++t) {
    const size_t row = static_cast<size_t>(t) * n;
    state_scene.push_back(first + t);
    policy_version.push_back(c.policy_version());
    const bool ends =
        e < c.episode_ends_size() && c.episode_ends(e).step() == static_cast<uint32_t>(t);
    int next = first + t + 1;
    bool all_done = false;
    if (ends) {
      const auto& end = c.episode_ends(e++);
      const int32_t* goals =
          end.final_goals_size() > 0 ? end.final_goals().data() : c.goals().data() + row;
      next = add_scene(end.final_positions().data(), goals,
                       reinterpret_cast<const uint8_t*>(end.final_done().data()));
      all_done = !end.truncated();
    }
    next_scene.push_back(next);
    breaks.push_back(ends || t + 1 == t_steps);
    const uint8_t* next_done = scene(next).done;
    for (size_t i = 0; i < n; ++i) {
      const bool acted = !done[row + i];
      actions.push_back(acts[row + i]);
      active.push_back(acted);
      terminal.push_back(all_done || next_done[i]);
      log_probs.push_back(c.log_probs(static_cast<int>(row + i)));
      behaviour_values.push_back(c.values(static_cast<int>(row + i)));
      rewards.push_back(c.rewards(static_cast<int>(row + i)));
      active_samples_ += acted;
    }
  }
  ++chunks_;
}

}  // namespace gp
