#include "planners/distance_table.h"

namespace gp {

std::vector<int32_t> bfs_distances(const GridMap& map, int goal) {
  std::vector<int32_t> dist(map.num_nodes());
  std::vector<int32_t> queue;
  bfs_distances_into(map, goal, dist.data(), queue);
  return dist;
}

const std::vector<int32_t>& DistanceCache::to(int goal) {
  auto& slot = tables_[goal];
  if (!slot) slot = std::make_unique<std::vector<int32_t>>(bfs_distances(*map_, goal));
  return *slot;
}

}  // namespace gp
