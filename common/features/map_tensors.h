#pragma once
// Per-map buffers a model reads beside every FeatureBatch, built once per map
// (the map is immutable). Contiguous and row-major, for torch::from_blob:
//
//   free_mask      float32 [H, W]   1 on free cells, 0 on obstacles
//   cell_of_node   int64   [V]      y * W + x of node v, so a sparse model
//                                   gathers node rows from a flattened grid
//   edge_index     int64   [2, E]   row 0 sources, row 1 targets, node ids;
//                                   for each node in id order, its legal moves
//                                   N, E, S, W; every edge appears in both
//                                   directions, E = sum of node degrees
//   static_planes  float32 [kNumStaticNodeChannels, H, W]  the map-only node
//                                   channels of feature_batch.h (free mask,
//                                   type one-hot, degree / 4)
//
// V = GridMap::num_nodes(), H and W the map's height and width.

#include <cstdint>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp {

struct MapTensors {
  explicit MapTensors(const GridMap& map);

  int height = 0;
  int width = 0;
  int num_nodes = 0;
  int64_t num_edges = 0;
  std::vector<float> free_mask;
  std::vector<int64_t> cell_of_node;
  std::vector<int64_t> edge_index;
  std::vector<float> static_planes;
};

// The largest finite BFS distance between two nodes (0 for a map of isolated
// nodes). One BFS per node, O(V * E): measured here about 10 ms for the
// default 40x40 warehouse and 170 ms for the 161x63 MovingAI warehouse.
int map_diameter(const GridMap& map);

}  // namespace gp
