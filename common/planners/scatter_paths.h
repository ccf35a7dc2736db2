#pragma once
// Space-utilisation paths ("scatter"): S. D. Han and J. Yu, "Optimizing Space
// Utilization for More Effective Multi-Robot Path Planning", ICRA 2022, as
// K. Okumura's lacam3 ("Engineering LaCAM*", AAMAS 2024) uses them to guide
// PIBT. Every robot gets a path to its goal at most `margin` steps longer
// than its shortest one, chosen to meet as few of the other robots' paths as
// possible: the same node at the same step, a swap, or a node where another
// robot's path has already ended. Paths are planned one robot at a time in a
// random order, against the others' current paths, and re-planned in rounds
// while the number of such meetings falls. The paths themselves are not a
// plan (they may still meet); a generator prefers each robot's next node on
// its path, when it is on it, and spreads the robots over the floor that way.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "planners/planner.h"

namespace gp {

class ScatterPaths {
 public:
  // `dist[i]`: robot i's distances to its goal (planners/distance_table.h),
  // kept alive by the caller. Stops after the round in which `time_limit_s`
  // passes, keeping the paths of the last complete round.
  ScatterPaths(const GridMap& map, const Task& task,
               const std::vector<const std::vector<int32_t>*>& dist, uint64_t seed, int margin,
               double time_limit_s);

  // Robot i's next node after `node` on its path, or -1 when `node` is not
  // on it (or is its goal).
  int next(int robot, int node) const {
    const auto& m = next_[static_cast<size_t>(robot)];
    const auto it = m.find(node);
    return it == m.end() ? -1 : it->second;
  }
  // Meetings between the paths kept, and the rounds planned.
  int64_t collisions() const { return kept_collisions_; }
  int rounds() const { return rounds_; }
  const std::vector<std::vector<int32_t>>& paths() const { return paths_; }

 private:
  int64_t meetings(int from, int to, int t_from) const;
  void enroll(int robot);
  void clear(int robot);
  bool plan_one(int robot, int margin);

  const GridMap& map_;
  const Task& task_;
  const std::vector<const std::vector<int32_t>*>& dist_;
  // at_[v][t]: robots whose path is on node v at step t; ends_[v]: the steps
  // at which paths end on v.
  std::vector<std::vector<std::vector<int32_t>>> at_;
  std::vector<std::vector<int32_t>> ends_;
  std::vector<std::vector<int32_t>> paths_;
  std::vector<std::unordered_map<int32_t, int32_t>> next_;
  int64_t collisions_ = 0, kept_collisions_ = 0;
  int rounds_ = 0;
  // plan_one()'s scratch: parent per node (-2 unvisited), visited nodes.
  std::vector<int32_t> parent_, used_;
};

}  // namespace gp
