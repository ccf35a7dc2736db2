#include "learner/rollout_batch.h"

#include <stdexcept>
#include <string>

namespace gp {

int RolloutBatch::add_scene(const int32_t* positions, const int32_t* goals, const uint8_t* done,
                            const float* priority, const uint8_t* held_flags, int n, int floor) {
  const int s = num_scenes();
  scene_begin_.push_back(static_cast<int64_t>(scene_positions_.size()));
  scene_n_.push_back(n);
  scene_floor_.push_back(floor);
  scene_positions_.insert(scene_positions_.end(), positions, positions + n);
  scene_goals_.insert(scene_goals_.end(), goals, goals + n);
  scene_done_.insert(scene_done_.end(), done, done + n);
  if (priority) {
    scene_priority_.insert(scene_priority_.end(), priority, priority + n);
  } else {
    scene_priority_.resize(scene_priority_.size() + static_cast<size_t>(n), 0.0f);
  }
  if (held_flags) {
    scene_held_.insert(scene_held_.end(), held_flags, held_flags + n);
  } else {
    scene_held_.resize(scene_held_.size() + static_cast<size_t>(n), 0);
  }
  return s;
}

SceneView RolloutBatch::scene(int s) const {
  const size_t at = static_cast<size_t>(scene_begin_[static_cast<size_t>(s)]);
  SceneView view{scene_positions_.data() + at, scene_goals_.data() + at, scene_done_.data() + at,
                 scene_n_[static_cast<size_t>(s)]};
  view.priority = scene_priority_.data() + at;
  view.held = scene_held_.data() + at;
  return view;
}

void RolloutBatch::clear() {
  chunks_ = 0;
  expert_chunks_ = 0;
  active_samples_ = 0;
  floors_.clear();
  scene_begin_.clear();
  scene_n_.clear();
  scene_floor_.clear();
  scene_positions_.clear();
  scene_goals_.clear();
  scene_done_.clear();
  scene_priority_.clear();
  scene_held_.clear();
  for (auto* v : {&state_scene, &next_scene}) v->clear();
  for (auto* v : {&breaks, &actions, &active, &terminal, &expert, &expert_planned, &held})
    v->clear();
  for (auto* v : {&log_probs, &behaviour_values, &rewards}) v->clear();
  policy_version.clear();
  robot_begin.assign(1, 0);
}

void RolloutBatch::add(const graphprox::proto::TrajectoryChunk& c,
                       std::shared_ptr<const GridMap> floor) {
  if (n_ > 0 && c.num_robots() != static_cast<uint32_t>(n_)) {
    throw std::invalid_argument("RolloutBatch::add: chunk has " + std::to_string(c.num_robots()) +
                                " robots, the batch " + std::to_string(n_));
  }
  int floor_id = -1;
  if (floor) {
    for (size_t f = 0; f < floors_.size() && floor_id < 0; ++f) {
      if (floors_[f] == floor) floor_id = static_cast<int>(f);
    }
    if (floor_id < 0) {
      floor_id = static_cast<int>(floors_.size());
      floors_.push_back(std::move(floor));
    }
  }
  const int n = static_cast<int>(c.num_robots());
  const int t_steps = static_cast<int>(c.steps());
  const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
  const auto* acts = reinterpret_cast<const uint8_t*>(c.actions().data());
  const bool labelled = !c.expert_actions().empty();
  const auto* expert_acts = reinterpret_cast<const uint8_t*>(c.expert_actions().data());
  const auto* planned = c.expert_planned().empty()
                            ? nullptr
                            : reinterpret_cast<const uint8_t*>(c.expert_planned().data());
  const size_t un = static_cast<size_t>(n);
  const int first = num_scenes();
  const float* priority = c.priority_size() > 0 ? c.priority().data() : nullptr;
  const auto* held_flags =
      c.held().empty() ? nullptr : reinterpret_cast<const uint8_t*>(c.held().data());
  for (int t = 0; t <= t_steps; ++t) {
    add_scene(c.positions().data() + t * un, c.goals().data() + t * un, done + t * un,
              priority ? priority + t * un : nullptr, held_flags ? held_flags + t * un : nullptr, n,
              floor_id);
  }
  int e = 0;  // next episode end
  for (int t = 0; t < t_steps; ++t) {
    const size_t row = static_cast<size_t>(t) * un;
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
                       reinterpret_cast<const uint8_t*>(end.final_done().data()),
                       end.final_priority_size() > 0 ? end.final_priority().data() : nullptr,
                       nullptr, n, floor_id);  // values only: they do not read the mask
      all_done = !end.truncated();
    }
    next_scene.push_back(next);
    breaks.push_back(ends || t + 1 == t_steps);
    const uint8_t* next_done = scene(next).done;
    for (size_t i = 0; i < un; ++i) {
      const bool acted = !done[row + i];
      actions.push_back(acts[row + i]);
      active.push_back(acted);
      terminal.push_back(all_done || next_done[i]);
      expert.push_back(labelled ? expert_acts[row + i] : kNoExpert);
      expert_planned.push_back(planned ? planned[row + i] : 0);
      held.push_back(held_flags ? held_flags[row + i] : 0);
      log_probs.push_back(c.log_probs(static_cast<int>(row + i)));
      behaviour_values.push_back(c.values(static_cast<int>(row + i)));
      rewards.push_back(c.rewards(static_cast<int>(row + i)));
      active_samples_ += acted;
    }
    robot_begin.push_back(static_cast<int64_t>(actions.size()));
  }
  ++chunks_;
  expert_chunks_ += labelled;
}

}  // namespace gp
