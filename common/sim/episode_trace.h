#pragma once
// One episode frame by frame, as the simulator saw it: what `graphprox
// render` draws and `graphprox plan` writes. Frame 0 is the state after
// reset(), frame t the state after step t.

#include <cstdint>
#include <vector>

#include "sim/episode_metrics.h"
#include "sim/warehouse_sim.h"

namespace gp {

class EpisodeTrace {
 public:
  // Clears the trace and records frame 0 from a freshly reset simulator.
  void start(const WarehouseSim& sim);
  // Records the frame after a step.
  void record(const WarehouseSim& sim);

  int robots() const { return robots_; }
  int frames() const { return frames_; }
  bool lifelong() const { return lifelong_; }
  const int32_t* positions(int frame) const { return positions_.data() + row(frame); }
  const int32_t* goals(int frame) const { return goals_.data() + row(frame); }
  // 1 where the step into `frame` blocked the robot's own move (always 0 in frame 0).
  const uint8_t* blocked(int frame) const { return blocked_.data() + row(frame); }
  // Robots on their goal and done (classic mode), or goals reached so far (lifelong).
  int arrived(int frame) const { return arrived_[frame]; }
  // Collisions prevented up to and including `frame`.
  int64_t collisions(int frame) const { return collisions_[frame]; }
  // The metrics at the last frame (final once the episode is over).
  const EpisodeMetrics& metrics() const { return metrics_; }

 private:
  size_t row(int frame) const { return static_cast<size_t>(frame) * robots_; }

  int robots_ = 0, frames_ = 0;
  bool lifelong_ = false;
  std::vector<int32_t> positions_, goals_;
  std::vector<uint8_t> blocked_;
  std::vector<int> arrived_;
  std::vector<int64_t> collisions_;
  EpisodeMetrics metrics_;
};

}  // namespace gp
