#pragma once
// An actor's draw of the floor and robot count of each training episode
// (config floors.*): a family by weight, a width and a height uniformly from
// [min_size, max_size] (warehouse/floor_families.h draws the floor itself),
// then a robot density uniformly from [min_density, bound] and
// robots = round(density * free cells of the floor's largest component),
// clamped to 1..max_robots and to the cells that leave every robot a goal.
//
// The density curriculum: bound starts at curriculum.start (without a
// curriculum it is max_density) and rises by curriculum.step, up to
// max_density, whenever the last curriculum.window episodes recorded since
// the previous rise averaged curriculum.advance_success percent success.
//
// With floors.lifelong_fraction, that share of the episodes has lifelong
// goals, half of those on the floor's shelf faces (when it has two or more),
// half on any free cell; record() is for one-shot episodes only.
//
// Draw d is seeded with derive_seed(seed, d), so an actor's sequence of
// floors replays from its seed.
#include <cstdint>
#include <deque>
#include <memory>

#include "config/training_config.h"
#include "warehouse/grid_map.h"
#include "warehouse/lifelong_tasks.h"

namespace gp {

struct EpisodeFloor {
  std::shared_ptr<const GridMap> map;
  int robots = 0;
  uint64_t seed = 0;  // of this draw; the episode's tasks derive from it
  // floors.lifelong_fraction: this episode has lifelong goals, from `goals`
  // (null: uniform free cells).
  bool lifelong = false;
  std::shared_ptr<const LifelongTasks> goals;
};

class EpisodeFloors {
 public:
  EpisodeFloors(const TrainingFloorsConfig& config, uint64_t seed);
  EpisodeFloor draw();
  // The success (percent) of a one-shot episode that ended; drives the curriculum.
  void record(double success_percent);
  double density_bound() const { return bound_; }
  uint64_t draws() const { return draws_; }

 private:
  TrainingFloorsConfig config_;
  uint64_t seed_;
  uint64_t draws_ = 0;
  double bound_;
  std::deque<double> window_;
  double window_sum_ = 0.0;
};

}  // namespace gp
