#pragma once
// Distance tables that route around robots parked on their goals (done robots
// in classic MAPF stay on their goal for good, so to everyone else they are
// obstacles). A table depends on the goal and on the set of parked nodes; the
// featuriser asks for the same few sets over and over (an episode's parked set
// grows one robot at a time), so tables are cached by (goal, parked set).
// Memory is bounded: when the tables would pass `max_bytes`, the cache is
// emptied and refilled. Not thread-safe.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp {

class ParkedDistances {
 public:
  explicit ParkedDistances(std::shared_ptr<const GridMap> map, size_t max_bytes = size_t{64} << 20);

  // The parked nodes of the next lookups, in any order (copied).
  void set_parked(const int32_t* nodes, int count);
  // Distances from every node to `goal` with the parked nodes blocked
  // (kUnreachable on them and wherever they cut the map). Valid until the next
  // call of either method.
  const int32_t* to(int goal);

  size_t tables() const { return tables_.size(); }
  uint64_t computed() const { return computed_; }

 private:
  struct Table {
    int goal = -1;
    std::vector<int32_t> parked;  // sorted
    std::vector<int32_t> dist;
  };

  std::shared_ptr<const GridMap> map_;
  size_t max_tables_;
  std::vector<int32_t> parked_;  // sorted
  uint64_t parked_hash_ = 0;
  std::vector<uint8_t> blocked_;  // per node
  std::vector<int32_t> queue_;
  std::unordered_map<uint64_t, Table> tables_;
  uint64_t computed_ = 0;
};

}  // namespace gp
