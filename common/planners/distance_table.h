#pragma once
// Shortest-path (BFS) distances to goal nodes, the true-distance heuristic of
// the planners and the "distance change per action" feature of the model.
// Tables are computed on first use and kept; one DistanceCache per map.
// Not thread-safe: give each thread its own cache.

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "warehouse/bfs.h"
#include "warehouse/grid_map.h"

namespace gp {

// Distances from every node to `goal` (kUnreachable where there is no path).
std::vector<int32_t> bfs_distances(const GridMap& map, int goal);

class DistanceCache {
 public:
  explicit DistanceCache(std::shared_ptr<const GridMap> map) : map_(std::move(map)) {}

  // The table for `goal`; the reference stays valid as long as the cache.
  const std::vector<int32_t>& to(int goal);
  int32_t distance(int from, int goal) { return to(goal)[from]; }
  const GridMap& map() const { return *map_; }

 private:
  std::shared_ptr<const GridMap> map_;
  std::unordered_map<int, std::unique_ptr<std::vector<int32_t>>> tables_;
};

}  // namespace gp
