#include "warehouse/tasks.h"

#include <gtest/gtest.h>

#include <set>

#include "test_maps.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

void expect_valid(const GridMap& m, const Task& t, int component) {
  std::set<int> starts(t.starts.begin(), t.starts.end()), goals(t.goals.begin(), t.goals.end());
  EXPECT_EQ(static_cast<int>(starts.size()), t.num_robots());
  EXPECT_EQ(static_cast<int>(goals.size()), t.num_robots());
  for (int i = 0; i < t.num_robots(); ++i) {
    EXPECT_NE(t.starts[i], t.goals[i]);
    EXPECT_EQ(m.component_of(t.starts[i]), component);
    EXPECT_EQ(m.component_of(t.goals[i]), component);
  }
}

TEST(RandomTaskSource, DistinctStartsAndGoalsInTheLargestComponent) {
  auto m = test::map_from_rows({"..@....", "..@....", "@@@....", "......."});
  RandomTaskSource src(m, 10, 5);
  Task t;
  for (uint64_t e = 0; e < 200; ++e) {
    src.make(e, t);
    expect_valid(*m, t, m->largest_component());
  }
}

TEST(RandomTaskSource, FillsTheWholeComponentWhenAsked) {
  auto m = test::map_from_rows({"...", "...", "..."});
  RandomTaskSource src(m, 9, 1);
  Task t;
  for (uint64_t e = 0; e < 100; ++e) {
    src.make(e, t);
    expect_valid(*m, t, 0);
  }
}

TEST(RandomTaskSource, EpisodeTasksDependOnlyOnSeedAndIndex) {
  auto m = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  RandomTaskSource a(m, 30, 9), b(m, 30, 9), c(m, 30, 10);
  Task ta, tb, tc;
  a.make(3, ta);
  b.make(0, tb);  // a different history must not matter
  b.make(3, tb);
  c.make(3, tc);
  EXPECT_EQ(ta.starts, tb.starts);
  EXPECT_EQ(ta.goals, tb.goals);
  EXPECT_NE(ta.starts, tc.starts);
  a.make(4, tc);
  EXPECT_NE(ta.starts, tc.starts);
}

TEST(RandomTaskSource, RejectsMoreRobotsThanCells) {
  auto m = test::map_from_rows({"..@", "@@@"});
  EXPECT_THROW(RandomTaskSource(m, 3, 0), std::invalid_argument);
  EXPECT_THROW(RandomTaskSource(m, 0, 0), std::invalid_argument);
  EXPECT_NO_THROW(RandomTaskSource(m, 2, 0));
}

Scenario make_scen(const GridMap& m, int rows) {
  Scenario s;
  s.path = "test.scen";
  for (int i = 0; i < rows; ++i) {
    ScenarioEntry e;
    e.map_name = "test.map";
    e.map_width = m.width();
    e.map_height = m.height();
    e.start_x = i;
    e.start_y = 0;
    e.goal_x = i;
    e.goal_y = 2;
    e.line = i + 2;
    s.entries.push_back(e);
  }
  return s;
}

TEST(ScenarioTaskSource, EpisodeZeroTakesTheFirstRowsLaterOnesDrawDistinctRows) {
  auto m = test::map_from_rows({"........", "........", "........"});
  ScenarioTaskSource src(m, make_scen(*m, 8), 3, 11);
  Task t;
  src.make(0, t);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.starts[i], m->node_at(i, 0));
    EXPECT_EQ(t.goals[i], m->node_at(i, 2));
  }
  bool differs = false;
  for (uint64_t e = 1; e < 20; ++e) {
    src.make(e, t);
    std::set<int> rows;
    for (int i = 0; i < 3; ++i) {
      const int row = m->x_of(t.starts[i]);
      rows.insert(row);
      EXPECT_EQ(t.goals[i], m->node_at(row, 2));  // start and goal stay paired
    }
    EXPECT_EQ(rows.size(), 3u);
    differs |= *rows.begin() != 0 || *rows.rbegin() != 2;
  }
  EXPECT_TRUE(differs);
}

TEST(ScenarioTaskSource, RejectsMoreRobotsThanRows) {
  auto m = test::map_from_rows({"....", "....", "...."});
  EXPECT_THROW(ScenarioTaskSource(m, make_scen(*m, 4), 5, 0), std::invalid_argument);
}

}  // namespace
}  // namespace gp
