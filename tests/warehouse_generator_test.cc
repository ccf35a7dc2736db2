#include "warehouse/warehouse_generator.h"

#include <gtest/gtest.h>

namespace gp {
namespace {

int count_type(const GridMap& m, NodeType t) {
  int n = 0;
  for (int v = 0; v < m.num_nodes(); ++v) n += m.node_type(v) == t;
  return n;
}

TEST(WarehouseGenerator, PaperSizesAreConnectedAndHaveEveryNodeType) {
  for (auto [w, h] : {std::pair{20, 20}, {40, 40}, {50, 50}, {160, 60}}) {
    WarehouseSpec spec;
    spec.width = w;
    spec.height = h;
    const GridMap m = generate_warehouse(spec);
    SCOPED_TRACE(spec.describe());
    EXPECT_EQ(m.width(), w);
    EXPECT_EQ(m.height(), h);
    EXPECT_EQ(m.num_components(), 1);
    EXPECT_GT(m.num_nodes(), m.num_cells() / 2);
    EXPECT_LT(m.num_nodes(), m.num_cells());
    for (NodeType t :
         {NodeType::kAisle, NodeType::kPick, NodeType::kStation, NodeType::kIntersection}) {
      EXPECT_GT(count_type(m, t), 0) << node_type_name(t);
    }
  }
}

TEST(WarehouseGenerator, BorderCorridorIsFreeAndStationsSitOnLeftAndRightEdges) {
  const GridMap m = generate_warehouse(WarehouseSpec{});
  for (int x = 0; x < m.width(); ++x) {
    EXPECT_TRUE(m.is_free(x, 0));
    EXPECT_TRUE(m.is_free(x, m.height() - 1));
  }
  for (int v = 0; v < m.num_nodes(); ++v) {
    if (m.node_type(v) == NodeType::kStation) {
      EXPECT_TRUE(m.x_of(v) == 0 || m.x_of(v) == m.width() - 1);
    }
  }
}

TEST(WarehouseGenerator, SingleLaneAislesAreOneCellWide) {
  WarehouseSpec spec;
  spec.aisle_width = 1;
  spec.cross_aisle_width = 1;
  spec.border_width = 1;
  spec.shelf_depth = 1;
  const GridMap m = generate_warehouse(spec);
  EXPECT_EQ(m.num_components(), 1);
  // Some free cell has shelves directly north and south of it.
  bool single_lane = false;
  for (int v = 0; v < m.num_nodes() && !single_lane; ++v) {
    const int x = m.x_of(v), y = m.y_of(v);
    single_lane = m.in_bounds(x, y - 1) && m.in_bounds(x, y + 1) && !m.is_free(x, y - 1) &&
                  !m.is_free(x, y + 1);
  }
  EXPECT_TRUE(single_lane);
}

TEST(WarehouseGenerator, SeedDrivesVariationOnly) {
  WarehouseSpec spec;
  spec.shelf_gap_prob = 0.2;
  spec.pillars = 10;
  spec.seed = 3;
  const GridMap a = generate_warehouse(spec), b = generate_warehouse(spec);
  spec.seed = 4;
  const GridMap c = generate_warehouse(spec);
  auto cells = [](const GridMap& m) {
    std::string s;
    for (int y = 0; y < m.height(); ++y)
      for (int x = 0; x < m.width(); ++x) s += m.is_free(x, y) ? '.' : '@';
    return s;
  };
  EXPECT_EQ(cells(a), cells(b));
  EXPECT_NE(cells(a), cells(c));
  EXPECT_EQ(a.num_components(), 1);
  EXPECT_EQ(c.num_components(), 1);
}

TEST(WarehouseGenerator, RejectsFloorsTooSmallForOneShelf) {
  WarehouseSpec spec;
  spec.width = 10;
  spec.shelf_length = 8;  // 10 - 2 * 2 border = 6 < 8
  EXPECT_THROW(generate_warehouse(spec), std::invalid_argument);
  spec = WarehouseSpec{};
  spec.aisle_width = 0;
  EXPECT_THROW(generate_warehouse(spec), std::invalid_argument);
}

}  // namespace
}  // namespace gp
