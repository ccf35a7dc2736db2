// The cells of a floor in SVG (episode_svg.h): whether a map has cells of a
// kind, and one path outlining all of them.
#pragma once

#include <string>

#include "warehouse/grid_map.h"

namespace gp::svg {

bool has_cells(const GridMap& map, Cell kind);

// One path (the d attribute) outlining every cell of `kind` at c px per
// cell, merged into horizontal runs.
std::string cells_path(const GridMap& map, Cell kind, int c);

}  // namespace gp::svg
