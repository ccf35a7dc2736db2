#include "warehouse/grid_map.h"

#include <gtest/gtest.h>

#include "test_maps.h"

namespace gp {
namespace {

TEST(GridMap, NodesAreFreeCellsInRowMajorOrder) {
  auto m = test::map_from_rows({"..@", "@..", "..."});
  EXPECT_EQ(m->num_nodes(), 7);
  EXPECT_EQ(m->node_at(0, 0), 0);
  EXPECT_EQ(m->node_at(1, 0), 1);
  EXPECT_EQ(m->node_at(2, 0), -1);
  EXPECT_EQ(m->node_at(0, 1), -1);
  EXPECT_EQ(m->node_at(1, 1), 2);
  EXPECT_EQ(m->node_at(-1, 0), -1);
  EXPECT_EQ(m->node_at(3, 0), -1);
  for (int v = 0; v < m->num_nodes(); ++v) EXPECT_EQ(m->node_at(m->x_of(v), m->y_of(v)), v);
}

TEST(GridMap, MovesFollowCompassAndStopAtWallsAndEdges) {
  auto m = test::map_from_rows({"...", ".@.", "..."});
  const int centre_top = m->node_at(1, 0);
  EXPECT_EQ(m->next(centre_top, kWait), centre_top);
  EXPECT_EQ(m->next(centre_top, kNorth), -1);  // off the map
  EXPECT_EQ(m->next(centre_top, kSouth), -1);  // obstacle
  EXPECT_EQ(m->next(centre_top, kEast), m->node_at(2, 0));
  EXPECT_EQ(m->next(centre_top, kWest), m->node_at(0, 0));
  EXPECT_EQ(m->next(m->node_at(0, 1), kNorth), m->node_at(0, 0));
  EXPECT_EQ(m->next(m->node_at(0, 1), kSouth), m->node_at(0, 2));
}

TEST(GridMap, NodeTypesAndDegrees) {
  auto m = test::map_from_rows({"$....", "..@..", "....."});
  EXPECT_EQ(m->node_type(m->node_at(0, 0)), NodeType::kStation);
  EXPECT_EQ(m->node_type(m->node_at(2, 0)), NodeType::kPick);          // beside the obstacle
  EXPECT_EQ(m->node_type(m->node_at(0, 1)), NodeType::kIntersection);  // 3 free neighbours
  EXPECT_EQ(m->node_type(m->node_at(4, 0)), NodeType::kAisle);         // corner, degree 2
  EXPECT_EQ(m->degree(m->node_at(4, 0)), 2);
  EXPECT_EQ(m->degree(m->node_at(3, 1)), 3);
  EXPECT_EQ(m->degree(m->node_at(0, 1)), 3);
}

TEST(GridMap, ComponentsSeparateWalledOffRegions) {
  auto m = test::map_from_rows({"..@.", "..@.", "@@@.", "...."});
  // Left block {4 cells} and the right/bottom L {7 cells}.
  EXPECT_EQ(m->num_components(), 2);
  EXPECT_EQ(m->component_nodes(m->largest_component()).size(), 7u);
  EXPECT_NE(m->component_of(m->node_at(0, 0)), m->component_of(m->node_at(3, 0)));
  EXPECT_EQ(m->component_of(m->node_at(3, 0)), m->component_of(m->node_at(0, 3)));
}

TEST(GridMap, RejectsInconsistentSizes) {
  EXPECT_THROW(GridMap(2, 2, std::vector<Cell>(3, Cell::kFree), "x"), std::invalid_argument);
  EXPECT_THROW(GridMap(0, 2, {}, "x"), std::invalid_argument);
}

TEST(GridMap, FingerprintDependsOnCellsAndShapeNotName) {
  auto a = test::map_from_rows({"...", ".@.", "..."});
  auto same = test::map_from_rows({"...", ".@.", "..."});
  auto moved = test::map_from_rows({"...", "@..", "..."});
  EXPECT_EQ(a->fingerprint(), same->fingerprint());
  EXPECT_NE(a->fingerprint(), moved->fingerprint());
  // The same nine free cells as 3x3 and as 9x1.
  EXPECT_NE(test::map_from_rows({"...", "...", "..."})->fingerprint(),
            test::map_from_rows({"........."})->fingerprint());
}

}  // namespace
}  // namespace gp
