#include "features/map_tensors.h"

#include <algorithm>

#include "features/feature_batch.h"
#include "planners/distance_table.h"

namespace gp {

MapTensors::MapTensors(const GridMap& map)
    : height(map.height()), width(map.width()), num_nodes(map.num_nodes()) {
  const size_t cells = static_cast<size_t>(map.num_cells());
  free_mask.assign(cells, 0.0f);
  cell_of_node.resize(static_cast<size_t>(num_nodes));
  static_planes.assign(kNumStaticNodeChannels * cells, 0.0f);
  std::vector<int64_t> sources, targets;
  for (int v = 0; v < num_nodes; ++v) {
    const int c = map.cell_of(v);
    cell_of_node[v] = c;
    free_mask[c] = 1.0f;
    static_planes[kNodeFree * cells + c] = 1.0f;
    static_planes[(kNodeTypeBase + static_cast<int>(map.node_type(v))) * cells + c] = 1.0f;
    static_planes[kNodeDegree * cells + c] = static_cast<float>(map.degree(v)) / 4.0f;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map.next(v, a);
      if (u < 0) continue;
      sources.push_back(v);
      targets.push_back(u);
    }
  }
  num_edges = static_cast<int64_t>(sources.size());
  edge_index = std::move(sources);
  edge_index.insert(edge_index.end(), targets.begin(), targets.end());
}

int map_diameter(const GridMap& map) {
  int32_t diameter = 0;
  for (int v = 0; v < map.num_nodes(); ++v) {
    for (const int32_t d : bfs_distances(map, v)) {
      if (d != kUnreachable) diameter = std::max(diameter, d);
    }
  }
  return diameter;
}

}  // namespace gp
