#include "floors/episode_floors.h"

#include <algorithm>
#include <cmath>

#include "util/input_error.h"
#include "util/rng.h"
#include "warehouse/floor_families.h"

namespace gp {

EpisodeFloors::EpisodeFloors(const TrainingFloorsConfig& config, uint64_t seed)
    : config_(config),
      seed_(seed),
      bound_(config.curriculum ? config.curriculum_start : config.max_density) {}

EpisodeFloor EpisodeFloors::draw() {
  EpisodeFloor out;
  out.seed = derive_seed(seed_, draws_++);
  Rng rng(derive_seed(out.seed, 0));
  out.map = std::make_shared<const GridMap>(sample_floor(
      config_.family_weights, config_.min_size, config_.max_size, derive_seed(out.seed, 1)));
  const int component = out.map->largest_component();
  const int free = component < 0 ? 0 : static_cast<int>(out.map->component_nodes(component).size());
  const double lo = config_.min_density, hi = std::max(lo, bound_);
  const double density = lo + (hi - lo) * rng.uniform();
  // Starts and goals are distinct sets, a goal never its own start: at most free - 1 robots.
  const int most = std::max(1, std::min(config_.max_robots, free - 1));
  out.robots = std::clamp(static_cast<int>(std::lround(density * free)), 1, most);
  if (config_.lifelong_fraction > 0 && rng.uniform() < config_.lifelong_fraction) {
    out.lifelong = true;
    if (rng.uniform() < 0.5) {
      try {
        out.goals =
            std::make_shared<const LifelongTasks>(shelf_face_goals(*out.map, "shelf faces"));
      } catch (const InputError&) {
        // Fewer than 2 shelf faces (an open random grid): goals on free cells.
      }
    }
  }
  return out;
}

void EpisodeFloors::record(double success_percent) {
  if (!config_.curriculum || bound_ >= config_.max_density) return;
  window_.push_back(success_percent);
  window_sum_ += success_percent;
  if (static_cast<int>(window_.size()) > config_.curriculum_window) {
    window_sum_ -= window_.front();
    window_.pop_front();
  }
  if (static_cast<int>(window_.size()) < config_.curriculum_window) return;
  if (window_sum_ / static_cast<double>(window_.size()) < config_.curriculum_success) return;
  bound_ = std::min(config_.max_density, bound_ + config_.curriculum_step);
  window_.clear();
  window_sum_ = 0.0;
}

}  // namespace gp
