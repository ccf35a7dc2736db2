#pragma once
// Small maps for tests, drawn as rows: '.' free, '@' obstacle, '$' station.

#include <memory>
#include <string>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp::test {

inline std::shared_ptr<const GridMap> map_from_rows(const std::vector<std::string>& rows) {
  const int h = static_cast<int>(rows.size());
  const int w = static_cast<int>(rows.front().size());
  std::vector<Cell> cells;
  for (const std::string& r : rows) {
    for (char c : r)
      cells.push_back(c == '@' ? Cell::kObstacle : c == '$' ? Cell::kStation : Cell::kFree);
  }
  return std::make_shared<const GridMap>(w, h, std::move(cells), "test map");
}

}  // namespace gp::test
