#pragma once
// Procedural warehouse floors. The racks fill the middle of the floor as a
// grid of shelf blocks (shelf_depth rows by shelf_length columns), separated
// by aisles (aisle_width rows) and cross aisles (cross_aisle_width columns).
// A free corridor of border_width cells surrounds the racks; stations sit on
// the left and right edges, one every station_spacing rows. Optional seeded
// variation: shelf cells left open (gaps) and single-cell pillars in the
// aisles. Cells cut off from the main floor are turned into obstacles, so
// every free cell of a generated floor is reachable from every other.
//
// Example 40x40, aisles 2, blocks 2x8:   ..........
//                                         .@@@@@@@@.
//                                         .@@@@@@@@.
//                                         ..........

#include <cstdint>
#include <string>

#include "warehouse/grid_map.h"

namespace gp {

struct WarehouseSpec {
  int width = 40;
  int height = 40;
  int aisle_width = 2;
  int cross_aisle_width = 2;
  int shelf_depth = 2;
  int shelf_length = 8;
  int border_width = 2;
  int station_spacing = 4;
  double shelf_gap_prob = 0.0;
  int pillars = 0;
  uint64_t seed = 0;

  // "warehouse WxH aisle A ..." for logs and map names.
  std::string describe() const;
};

// Throws std::invalid_argument naming the offending setting (for example a
// floor too small to hold one shelf block).
GridMap generate_warehouse(const WarehouseSpec& spec);

}  // namespace gp
