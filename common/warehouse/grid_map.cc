#include "warehouse/grid_map.h"

#include <stdexcept>

namespace gp {

const char* action_name(int action) {
  static const char* const kNames[kNumActions] = {"wait", "north", "east", "south", "west"};
  return action >= 0 && action < kNumActions ? kNames[action] : "invalid";
}

const char* node_type_name(NodeType t) {
  switch (t) {
    case NodeType::kAisle:
      return "aisle";
    case NodeType::kPick:
      return "pick";
    case NodeType::kStation:
      return "station";
    case NodeType::kIntersection:
      return "intersection";
  }
  return "invalid";
}

GridMap::GridMap(int width, int height, std::vector<Cell> cells, std::string name)
    : width_(width), height_(height), cells_(std::move(cells)), name_(std::move(name)) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("GridMap: non-positive size");
  if (cells_.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    throw std::invalid_argument("GridMap: cell count does not match width * height");
  }
  fingerprint_ = 14695981039346656037ull;
  auto mix = [this](uint64_t byte) { fingerprint_ = (fingerprint_ ^ byte) * 1099511628211ull; };
  for (int shift = 0; shift < 32; shift += 8) {
    mix((static_cast<uint32_t>(width) >> shift) & 0xff);
    mix((static_cast<uint32_t>(height) >> shift) & 0xff);
  }
  for (Cell c : cells_) mix(static_cast<uint8_t>(c));
  node_of_cell_.assign(cells_.size(), -1);
  for (int c = 0; c < num_cells(); ++c) {
    if (cells_[c] != Cell::kObstacle) {
      node_of_cell_[c] = static_cast<int32_t>(cell_of_node_.size());
      cell_of_node_.push_back(c);
    }
  }
  const int n = num_nodes();
  next_.assign(static_cast<size_t>(n) * kNumActions, -1);
  node_type_.assign(n, NodeType::kAisle);
  degree_.assign(n, 0);
  for (int v = 0; v < n; ++v) {
    const int x = x_of(v), y = y_of(v);
    next_[v * kNumActions + kWait] = v;
    bool beside_obstacle = false;
    for (int a = 1; a < kNumActions; ++a) {
      const int nx = x + kActionDx[a], ny = y + kActionDy[a];
      const int u = node_at(nx, ny);
      next_[v * kNumActions + a] = u;
      if (u >= 0) ++degree_[v];
      if (in_bounds(nx, ny) && u < 0) beside_obstacle = true;
    }
    if (cell(x, y) == Cell::kStation) {
      node_type_[v] = NodeType::kStation;
    } else if (beside_obstacle) {
      node_type_[v] = NodeType::kPick;
    } else if (degree_[v] >= 3) {
      node_type_[v] = NodeType::kIntersection;
    }
  }

  // Components by breadth-first search; the visit order doubles as the queue.
  component_.assign(n, -1);
  for (int s = 0; s < n; ++s) {
    if (component_[s] >= 0) continue;
    const int id = static_cast<int>(component_nodes_.size());
    std::vector<int32_t> members{s};
    component_[s] = id;
    for (size_t head = 0; head < members.size(); ++head) {
      const int v = members[head];
      for (int a = 1; a < kNumActions; ++a) {
        const int u = next(v, a);
        if (u >= 0 && component_[u] < 0) {
          component_[u] = id;
          members.push_back(u);
        }
      }
    }
    if (largest_component_ < 0 || members.size() > component_nodes_[largest_component_].size()) {
      largest_component_ = id;
    }
    component_nodes_.push_back(std::move(members));
  }
}

}  // namespace gp
