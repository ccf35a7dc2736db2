#pragma once
// The greedy baseline (method "greedy"), the sanity floor (docs/design.md, "The
// greedy floor"): each
// robot that is not done moves to a neighbour that no robot occupies now and
// that is strictly closer to its goal by BFS distance (uniformly among such
// neighbours), and waits when there is none. With probability epsilon it
// instead takes a uniformly random legal action (wait included) to break
// deadlocks. Done robots wait. Robots do not coordinate: two may pick the same
// free cell, and the simulator then blocks and counts the conflict.
// Randomness comes from begin_episode's seed only.

#include <memory>

#include "eval/controller.h"
#include "planners/distance_table.h"
#include "util/rng.h"

namespace gp {

class GreedyController final : public Controller {
 public:
  // Throws std::invalid_argument unless 0 <= epsilon <= 1.
  explicit GreedyController(double epsilon = 0.1);
  std::string name() const override { return "greedy"; }
  // Distance tables are kept across episodes on the same map.
  void begin_episode(const WarehouseSim& sim, uint64_t seed) override;
  void act(const WarehouseSim& sim, uint8_t* actions) override;

 private:
  double epsilon_;
  Rng rng_;
  std::unique_ptr<DistanceCache> cache_;
};

}  // namespace gp
