#include "planners/distance_table.h"

namespace gp {

std::vector<int32_t> bfs_distances(const GridMap& map, int goal) {
  std::vector<int32_t> dist(map.num_nodes(), kUnreachable);
  std::vector<int32_t> queue;
  queue.reserve(map.num_nodes());
  dist[goal] = 0;
  queue.push_back(goal);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map.next(v, a);  // moves are symmetric on a grid
      if (u >= 0 && dist[u] == kUnreachable) {
        dist[u] = dist[v] + 1;
        queue.push_back(u);
      }
    }
  }
  return dist;
}

const std::vector<int32_t>& DistanceCache::to(int goal) {
  auto& slot = tables_[goal];
  if (!slot) slot = std::make_unique<std::vector<int32_t>>(bfs_distances(*map_, goal));
  return *slot;
}

}  // namespace gp
