#pragma once
// The warehouse floor as a graph: every free cell is a node, and the four
// compass moves between free cells are its edges. Nodes are numbered in
// row-major order of their cells. Coordinates follow MovingAI: x = column,
// y = row, origin top-left; "north" is y - 1.
//
// A GridMap is immutable once built; simulators, planners and featurisers
// share one through std::shared_ptr<const GridMap>.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gp {

// The five actions, in the order the policy's logits use.
enum Action : uint8_t { kWait = 0, kNorth = 1, kEast = 2, kSouth = 3, kWest = 4 };
inline constexpr int kNumActions = 5;
// An imitation label's value where a state has no expert action
// (TrajectoryChunk.expert_actions).
inline constexpr uint8_t kNoLabel = 255;
inline constexpr std::array<int, kNumActions> kActionDx = {0, 0, 1, 0, -1};
inline constexpr std::array<int, kNumActions> kActionDy = {0, -1, 0, 1, 0};
const char* action_name(int action);

enum class Cell : uint8_t { kFree, kObstacle, kStation };

// Node types the model uses as static features. Priority when several apply:
// station > pick (free cell beside an obstacle or shelf) > intersection (three
// or more free neighbours) > aisle.
enum class NodeType : uint8_t { kAisle = 0, kPick = 1, kStation = 2, kIntersection = 3 };
inline constexpr int kNumNodeTypes = 4;
const char* node_type_name(NodeType t);

class GridMap {
 public:
  // cells is row-major, width * height entries. name is what the map is
  // called in messages (its path, or the generator settings).
  GridMap(int width, int height, std::vector<Cell> cells, std::string name);

  const std::string& name() const { return name_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int num_cells() const { return width_ * height_; }
  int num_nodes() const { return static_cast<int>(cell_of_node_.size()); }

  bool in_bounds(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  Cell cell(int x, int y) const { return cells_[y * width_ + x]; }
  bool is_free(int x, int y) const { return in_bounds(x, y) && cell(x, y) != Cell::kObstacle; }

  // Node id of cell (x, y), or -1 for an obstacle or a cell off the map.
  int node_at(int x, int y) const { return in_bounds(x, y) ? node_of_cell_[y * width_ + x] : -1; }
  int x_of(int node) const { return cell_of_node_[node] % width_; }
  int y_of(int node) const { return cell_of_node_[node] / width_; }
  int cell_of(int node) const { return cell_of_node_[node]; }

  // Node reached from `node` by `action`, or -1 when the move leaves the map
  // or enters an obstacle. kWait always returns `node`.
  int next(int node, int action) const { return next_[node * kNumActions + action]; }
  // The whole table, num_nodes * kNumActions entries, for hot loops.
  const int32_t* next_table() const { return next_.data(); }

  // Writes the legal actions at `node` (wait first) and returns how many.
  int legal_actions(int node, uint8_t out[kNumActions]) const {
    int count = 0;
    for (int a = 0; a < kNumActions; ++a) {
      if (next_[node * kNumActions + a] >= 0) out[count++] = static_cast<uint8_t>(a);
    }
    return count;
  }

  NodeType node_type(int node) const { return node_type_[node]; }
  int degree(int node) const { return degree_[node]; }

  // Connected components of the free cells (4-connected).
  int component_of(int node) const { return component_[node]; }
  int num_components() const { return static_cast<int>(component_nodes_.size()); }
  const std::vector<int32_t>& component_nodes(int component) const {
    return component_nodes_[component];
  }
  // The component with the most nodes (lowest id on ties).
  int largest_component() const { return largest_component_; }

  // FNV-1a over the size and every cell: equal for maps with the same cells
  // whatever their names, so an actor and the learner can check that they
  // simulate the same floor (TrajectoryChunk.map_hash).
  uint64_t fingerprint() const { return fingerprint_; }

 private:
  int width_;
  int height_;
  std::vector<Cell> cells_;
  std::string name_;
  std::vector<int32_t> node_of_cell_;
  std::vector<int32_t> cell_of_node_;
  std::vector<int32_t> next_;
  std::vector<NodeType> node_type_;
  std::vector<uint8_t> degree_;
  std::vector<int32_t> component_;
  std::vector<std::vector<int32_t>> component_nodes_;
  int largest_component_ = -1;
  uint64_t fingerprint_ = 0;
};

}  // namespace gp
