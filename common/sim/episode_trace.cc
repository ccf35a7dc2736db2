#include "sim/episode_trace.h"

#include <algorithm>

namespace gp {

void EpisodeTrace::start(const WarehouseSim& sim) {
  robots_ = sim.num_robots();
  frames_ = 0;
  lifelong_ = sim.config().lifelong_goals;
  positions_.clear();
  goals_.clear();
  blocked_.clear();
  arrived_.clear();
  collisions_.clear();
  record(sim);
}

void EpisodeTrace::record(const WarehouseSim& sim) {
  const int n = robots_;
  positions_.insert(positions_.end(), sim.positions(), sim.positions() + n);
  goals_.insert(goals_.end(), sim.goals(), sim.goals() + n);
  blocked_.insert(blocked_.end(), sim.last_step_blocked(), sim.last_step_blocked() + n);
  metrics_ = sim.metrics();
  arrived_.push_back(lifelong_ ? static_cast<int>(metrics_.goals_reached)
                               : static_cast<int>(std::count(sim.done(), sim.done() + n, 1)));
  collisions_.push_back(metrics_.collisions());
  ++frames_;
}

}  // namespace gp
