#pragma once
// A floor on the wire (proto Floor in wire.proto): its cells row by row as
// '.' free, '@' obstacle, 'S' station. Chunks of training floors carry it so
// the learner can rebuild the map they were played on.
#include <string>

#include "warehouse/grid_map.h"
#include "wire.pb.h"

namespace gp {

inline constexpr int kMaxFloorSide = 1024;

void write_floor(const GridMap& map, graphprox::proto::Floor* out);

// Throws std::invalid_argument saying what is wrong: a side outside
// 1..kMaxFloorSide, a cell count other than width * height, or a cell other
// than '.', '@' and 'S' (with its index).
GridMap read_floor(const graphprox::proto::Floor& floor);

}  // namespace gp
