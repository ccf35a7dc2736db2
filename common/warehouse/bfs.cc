#include "warehouse/bfs.h"

#include <algorithm>

namespace gp {

void bfs_distances_into(const GridMap& map, int goal, int32_t* dist, std::vector<int32_t>& queue,
                        const uint8_t* blocked) {
  std::fill(dist, dist + map.num_nodes(), kUnreachable);
  queue.clear();
  queue.reserve(map.num_nodes());
  dist[goal] = 0;
  queue.push_back(goal);
  for (size_t head = 0; head < queue.size(); ++head) {
    const int v = queue[head];
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map.next(v, a);  // moves are symmetric on a grid
      if (u >= 0 && dist[u] == kUnreachable && !(blocked && blocked[u])) {
        dist[u] = dist[v] + 1;
        queue.push_back(u);
      }
    }
  }
}

int64_t sum_of_shortest_paths(const GridMap& map, const Task& task) {
  std::vector<int32_t> dist(static_cast<size_t>(map.num_nodes())), queue;
  int64_t sum = 0;
  for (int i = 0; i < task.num_robots(); ++i) {
    bfs_distances_into(map, task.goals[i], dist.data(), queue);
    sum += dist[task.starts[i]];
  }
  return sum;
}

}  // namespace gp
