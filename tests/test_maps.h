#pragma once
// Small maps for tests, drawn as rows: '.' free, '@' obstacle, '$' station,
// and tasks on them by coordinates.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "warehouse/grid_map.h"
#include "warehouse/tasks.h"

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

// One robot per {start x, start y, goal x, goal y}.
inline Task task_of(const GridMap& m, const std::vector<std::array<int, 4>>& robots) {
  Task t;
  for (auto [sx, sy, gx, gy] : robots) {
    t.starts.push_back(m.node_at(sx, sy));
    t.goals.push_back(m.node_at(gx, gy));
  }
  return t;
}

}  // namespace gp::test
