#include "viz/map_svg.h"

namespace gp::svg {

bool has_cells(const GridMap& map, Cell kind) {
  for (int y = 0; y < map.height(); ++y)
    for (int x = 0; x < map.width(); ++x)
      if (map.cell(x, y) == kind) return true;
  return false;
}

std::string cells_path(const GridMap& map, Cell kind, int c) {
  std::string d;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width();) {
      if (map.cell(x, y) != kind) {
        ++x;
        continue;
      }
      int end = x;
      while (end < map.width() && map.cell(end, y) == kind) ++end;
      const std::string w = std::to_string((end - x) * c);
      d += "M" + std::to_string(x * c) + " " + std::to_string(y * c) + "h" + w + "v" +
           std::to_string(c) + "h-" + w + "z";
      x = end;
    }
  }
  return d;
}

}  // namespace gp::svg
