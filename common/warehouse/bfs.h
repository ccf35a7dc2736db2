#pragma once
// Breadth-first shortest-path distances on a GridMap: the true-distance
// heuristic of the planners, the distance features of the model and the
// simulator's progress reward all read these.

#include <cstdint>
#include <limits>
#include <vector>

#include "warehouse/grid_map.h"
#include "warehouse/tasks.h"

namespace gp {

inline constexpr int32_t kUnreachable = std::numeric_limits<int32_t>::max() / 4;

// Writes the distance from every node to `goal` into dist[0..num_nodes)
// (kUnreachable where there is no path). With `blocked` (one flag per node),
// paths do not pass through flagged nodes and those nodes are kUnreachable;
// `goal` itself must not be flagged. `queue` is scratch; it allocates only
// while its capacity is below num_nodes.
void bfs_distances_into(const GridMap& map, int goal, int32_t* dist, std::vector<int32_t>& queue,
                        const uint8_t* blocked = nullptr);

// The sum over robots of the distance from start to goal: the lower bound
// that "SoC / shortest" divides by. One BFS per robot into one buffer (a table
// per goal would hold robots x nodes distances on a large floor).
int64_t sum_of_shortest_paths(const GridMap& map, const Task& task);

}  // namespace gp
