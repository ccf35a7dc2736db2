#pragma once
// Procedural floor families for training on a new floor every episode
// (RunConfig.floors). Each family draws its own parameters from the seed, so
// one family already covers a broad range of layouts; docs/design.md
// "Training floors" lists the ranges. Every floor is deterministic in its
// seed, has exactly one connected component (cut-off cells become obstacles)
// and at least a quarter of its cells free. Only warehouses have stations.

#include <array>
#include <cstdint>

#include "warehouse/grid_map.h"

namespace gp {

enum class FloorFamily { kWarehouse, kRandom, kRooms, kMaze };
inline constexpr int kNumFloorFamilies = 4;
inline constexpr int kMinFloorSize = 8;
inline constexpr int kMaxFloorSize = 256;

// "warehouse", "random", "rooms", "maze" ("invalid" otherwise).
const char* floor_family_name(FloorFamily f);

// One floor of `family`, width x height cells (each in 8..256, else
// std::invalid_argument naming the value). The map's name says what was drawn,
// e.g. "maze 31x24 corridor 1 loops 0.10 seed 77".
GridMap generate_floor(FloorFamily family, int width, int height, uint64_t seed);

// A distribution over floors: the family by relative weight, width and height
// independently uniform in [min_size, max_size].
class FloorSampler {
 public:
  // Throws std::invalid_argument for a negative or non-finite weight, all
  // weights 0, or sizes outside 8 <= min_size <= max_size <= 256.
  FloorSampler(const std::array<double, kNumFloorFamilies>& weights, int min_size, int max_size);

  GridMap draw(uint64_t seed) const;

 private:
  std::array<double, kNumFloorFamilies> weights_;
  double total_ = 0;
  int min_size_;
  int max_size_;
};

// FloorSampler(weights, min_size, max_size).draw(seed).
GridMap sample_floor(const std::array<double, kNumFloorFamilies>& weights, int min_size,
                     int max_size, uint64_t seed);

}  // namespace gp
