#include "floors/floor_message.h"

#include <stdexcept>
#include <vector>

namespace gp {

void write_floor(const GridMap& map, graphprox::proto::Floor* out) {
  out->set_width(static_cast<uint32_t>(map.width()));
  out->set_height(static_cast<uint32_t>(map.height()));
  out->set_name(map.name());
  std::string& cells = *out->mutable_cells();
  cells.resize(static_cast<size_t>(map.num_cells()));
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      const Cell c = map.cell(x, y);
      cells[static_cast<size_t>(y) * map.width() + x] = c == Cell::kObstacle  ? '@'
                                                        : c == Cell::kStation ? 'S'
                                                                              : '.';
    }
  }
}

GridMap read_floor(const graphprox::proto::Floor& floor) {
  const uint32_t w = floor.width(), h = floor.height();
  if (w < 1 || h < 1 || w > kMaxFloorSide || h > kMaxFloorSide) {
    throw std::invalid_argument("floor: " + std::to_string(w) + "x" + std::to_string(h) +
                                " is not a floor size (sides 1.." + std::to_string(kMaxFloorSide) +
                                ")");
  }
  const size_t count = static_cast<size_t>(w) * h;
  if (floor.cells().size() != count) {
    throw std::invalid_argument("floor: " + std::to_string(floor.cells().size()) +
                                " cells, expected " + std::to_string(count));
  }
  std::vector<Cell> cells(count);
  for (size_t k = 0; k < count; ++k) {
    const char c = floor.cells()[k];
    if (c == '.') {
      cells[k] = Cell::kFree;
    } else if (c == '@') {
      cells[k] = Cell::kObstacle;
    } else if (c == 'S') {
      cells[k] = Cell::kStation;
    } else {
      throw std::invalid_argument("floor: cell " + std::to_string(k) + " is byte " +
                                  std::to_string(static_cast<uint8_t>(c)) +
                                  ", not '.', '@' or 'S'");
    }
  }
  return GridMap(static_cast<int>(w), static_cast<int>(h), std::move(cells), floor.name());
}

}  // namespace gp
