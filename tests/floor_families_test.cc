#include "warehouse/floor_families.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace gp {
namespace {

constexpr FloorFamily kFamilies[] = {FloorFamily::kWarehouse, FloorFamily::kRandom,
                                     FloorFamily::kRooms, FloorFamily::kMaze};
constexpr std::pair<int, int> kSizes[] = {{8, 8}, {16, 16}, {33, 46}, {64, 64}, {61, 13}};

int count_cells(const GridMap& m, Cell kind) {
  int n = 0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) n += m.cell(x, y) == kind;
  return n;
}

// A message containing `needle`, or a note that nothing (or something else) was thrown.
template <typename F>
std::string thrown_message(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument>";
}

TEST(FloorFamilies, NamesAreStable) {
  EXPECT_STREQ(floor_family_name(FloorFamily::kWarehouse), "warehouse");
  EXPECT_STREQ(floor_family_name(FloorFamily::kRandom), "random");
  EXPECT_STREQ(floor_family_name(FloorFamily::kRooms), "rooms");
  EXPECT_STREQ(floor_family_name(FloorFamily::kMaze), "maze");
}

TEST(FloorFamilies, EveryFloorIsOneComponentAQuarterFreeAndTheRightSize) {
  for (FloorFamily family : kFamilies) {
    for (auto [w, h] : kSizes) {
      for (uint64_t seed = 0; seed < 50; ++seed) {
        const GridMap m = generate_floor(family, w, h, seed);
        SCOPED_TRACE(m.name());
        ASSERT_EQ(m.width(), w);
        ASSERT_EQ(m.height(), h);
        ASSERT_EQ(m.num_components(), 1);
        ASSERT_EQ(static_cast<int>(m.component_nodes(0).size()), m.num_nodes());
        ASSERT_GE(4 * m.num_nodes(), m.num_cells());
        const std::string prefix = std::string(floor_family_name(family)) + " " +
                                   std::to_string(w) + "x" + std::to_string(h) + " ";
        ASSERT_EQ(m.name().rfind(prefix, 0), 0u);
        ASSERT_NE(m.name().find(" seed " + std::to_string(seed)), std::string::npos);
        ASSERT_EQ(m.name().find("fallback"), std::string::npos);
        if (family != FloorFamily::kRandom) {  // a random floor may draw no obstacle on 8x8
          ASSERT_LT(m.num_nodes(), m.num_cells());
        }
        if (family != FloorFamily::kWarehouse) {
          ASSERT_EQ(count_cells(m, Cell::kStation), 0);
        }
      }
    }
  }
}

TEST(FloorFamilies, WarehousesHaveStationsAndObstaclesEverywhereElseToo) {
  for (FloorFamily family : kFamilies) {
    int with_obstacles = 0, with_stations = 0;
    for (uint64_t seed = 0; seed < 20; ++seed) {
      const GridMap m = generate_floor(family, 32, 32, seed);
      with_obstacles += m.num_nodes() < m.num_cells();
      with_stations += count_cells(m, Cell::kStation) > 0;
    }
    SCOPED_TRACE(floor_family_name(family));
    EXPECT_EQ(with_obstacles, 20);
    EXPECT_EQ(with_stations, family == FloorFamily::kWarehouse ? 20 : 0);
  }
}

TEST(FloorFamilies, SameSeedSameFloorOtherSeedsMostlyOther) {
  for (FloorFamily family : kFamilies) {
    std::set<uint64_t> prints;
    for (uint64_t seed = 100; seed < 140; ++seed) {
      const GridMap a = generate_floor(family, 33, 46, seed);
      const GridMap b = generate_floor(family, 33, 46, seed);
      EXPECT_EQ(a.fingerprint(), b.fingerprint());
      EXPECT_EQ(a.name(), b.name());
      prints.insert(a.fingerprint());
    }
    EXPECT_GE(prints.size(), 36u) << floor_family_name(family);
  }
}

// The parameters a family draws show in the name; each must take several values.
TEST(FloorFamilies, ParametersVaryAcrossSeeds) {
  auto words_after = [](const std::string& name, const std::string& key) {
    const size_t at = name.find(" " + key + " ");
    if (at == std::string::npos) return std::string("<missing>");
    const size_t from = at + key.size() + 2;
    return name.substr(from, name.find(' ', from) - from);
  };
  struct Case {
    FloorFamily family;
    const char* key;
    size_t at_least;
  };
  for (const Case& c : {Case{FloorFamily::kWarehouse, "aisle", 2},
                        {FloorFamily::kWarehouse, "cross", 2},
                        {FloorFamily::kWarehouse, "shelf", 4},
                        {FloorFamily::kWarehouse, "border", 2},
                        {FloorFamily::kWarehouse, "stations", 5},
                        {FloorFamily::kWarehouse, "gaps", 5},
                        {FloorFamily::kWarehouse, "pillars", 3},
                        {FloorFamily::kRandom, "density", 10},
                        {FloorFamily::kRooms, "grid", 4},
                        {FloorFamily::kRooms, "doors", 10},
                        {FloorFamily::kMaze, "corridor", 2},
                        {FloorFamily::kMaze, "loops", 10}}) {
    std::set<std::string> values;
    for (uint64_t seed = 0; seed < 100; ++seed) {
      values.insert(words_after(generate_floor(c.family, 64, 64, seed).name(), c.key));
    }
    EXPECT_EQ(values.count("<missing>"), 0u) << c.key;
    EXPECT_GE(values.size(), c.at_least) << floor_family_name(c.family) << " " << c.key;
  }
  int storage = 0;
  for (uint64_t seed = 0; seed < 100; ++seed) {
    storage += generate_floor(FloorFamily::kWarehouse, 64, 64, seed).name().find(" storage ") !=
               std::string::npos;
  }
  EXPECT_GT(storage, 5);
  EXPECT_LT(storage, 95);
}

TEST(FloorFamilies, SingleLaneWarehouseAislesOccur) {
  int single_lane_floors = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const GridMap m = generate_floor(FloorFamily::kWarehouse, 40, 40, seed);
    if (m.name().find(" aisle 1 ") == std::string::npos) continue;
    // A free cell between obstacles north and south with free cells east and west.
    for (int v = 0; v < m.num_nodes(); ++v) {
      const int x = m.x_of(v), y = m.y_of(v);
      if (m.in_bounds(x, y - 1) && m.in_bounds(x, y + 1) && !m.is_free(x, y - 1) &&
          !m.is_free(x, y + 1) && m.is_free(x - 1, y) && m.is_free(x + 1, y)) {
        ++single_lane_floors;
        break;
      }
    }
  }
  EXPECT_GE(single_lane_floors, 5);
}

TEST(FloorFamilies, MazeCorridorsAreAsWideAsTheNameSays) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const GridMap m = generate_floor(FloorFamily::kMaze, 31, 24, seed);
    SCOPED_TRACE(m.name());
    const bool one = m.name().find(" corridor 1 ") != std::string::npos;
    // Corridor 1 never has a 2x2 free square (wall crossings stay); corridor 2 always has.
    int squares = 0;
    for (int y = 0; y + 1 < m.height(); ++y)
      for (int x = 0; x + 1 < m.width(); ++x)
        squares += m.is_free(x, y) && m.is_free(x + 1, y) && m.is_free(x, y + 1) &&
                   m.is_free(x + 1, y + 1);
    if (one) {
      EXPECT_EQ(squares, 0);
    } else {
      EXPECT_GT(squares, 0);
    }
  }
}

TEST(FloorSampler, RespectsWeights) {
  std::array<int, kNumFloorFamilies> seen{};
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const GridMap m = sample_floor({1.0, 0.0, 3.0, 1.0}, 8, 24, seed);
    for (int f = 0; f < kNumFloorFamilies; ++f) {
      const std::string prefix = std::string(floor_family_name(static_cast<FloorFamily>(f))) + " ";
      seen[f] += m.name().rfind(prefix, 0) == 0;
    }
  }
  EXPECT_EQ(seen[1], 0);
  EXPECT_EQ(seen[0] + seen[2] + seen[3], 200);
  EXPECT_GT(seen[2], seen[0]);  // 3:1, expected 120 vs 40
  EXPECT_GT(seen[2], seen[3]);
  EXPECT_GT(seen[0], 15);
  EXPECT_GT(seen[3], 15);

  for (int only = 0; only < kNumFloorFamilies; ++only) {
    std::array<double, kNumFloorFamilies> weights{};
    weights[only] = 0.5;
    const std::string prefix = std::string(floor_family_name(static_cast<FloorFamily>(only))) + " ";
    for (uint64_t seed = 0; seed < 50; ++seed) {
      EXPECT_EQ(sample_floor(weights, 8, 16, seed).name().rfind(prefix, 0), 0u);
    }
  }
}

TEST(FloorSampler, SizesStayInRangeAndHitBothEnds) {
  const FloorSampler sampler({1, 1, 1, 1}, 10, 14);
  std::set<int> widths, heights;
  std::set<uint64_t> prints;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const GridMap m = sampler.draw(seed);
    EXPECT_GE(m.width(), 10);
    EXPECT_LE(m.width(), 14);
    EXPECT_GE(m.height(), 10);
    EXPECT_LE(m.height(), 14);
    widths.insert(m.width());
    heights.insert(m.height());
    prints.insert(m.fingerprint());
    EXPECT_EQ(sampler.draw(seed).fingerprint(), m.fingerprint());
  }
  EXPECT_EQ(widths, (std::set<int>{10, 11, 12, 13, 14}));
  EXPECT_EQ(heights, (std::set<int>{10, 11, 12, 13, 14}));
  EXPECT_GE(prints.size(), 190u);
  EXPECT_EQ(sample_floor({0, 1, 0, 0}, 20, 20, 5).width(), 20);
}

TEST(FloorFamilies, InvalidArgumentsNameTheValue) {
  const std::array<double, kNumFloorFamilies> ones = {1, 1, 1, 1};
  EXPECT_NE(thrown_message([] { generate_floor(FloorFamily::kMaze, 7, 20, 1); }).find("7"),
            std::string::npos);
  EXPECT_NE(thrown_message([] { generate_floor(FloorFamily::kRooms, 20, 257, 1); }).find("257"),
            std::string::npos);
  EXPECT_NE(
      thrown_message([] { generate_floor(static_cast<FloorFamily>(9), 20, 20, 1); }).find("9"),
      std::string::npos);
  EXPECT_NE(thrown_message([&] { sample_floor(ones, 7, 20, 1); }).find("min_size 7"),
            std::string::npos);
  EXPECT_NE(thrown_message([&] { sample_floor(ones, 8, 257, 1); }).find("max_size 257"),
            std::string::npos);
  const std::string reversed = thrown_message([&] { sample_floor(ones, 40, 30, 1); });
  EXPECT_NE(reversed.find("40"), std::string::npos) << reversed;
  EXPECT_NE(reversed.find("30"), std::string::npos) << reversed;
  const std::string negative = thrown_message([] { sample_floor({1, -2.5, 1, 1}, 8, 9, 1); });
  EXPECT_NE(negative.find("-2.5"), std::string::npos) << negative;
  EXPECT_NE(negative.find("random"), std::string::npos) << negative;
  EXPECT_NE(thrown_message([] {
              sample_floor({0, 0, 0, 0}, 8, 9, 1);
            }).find("all 0"),
            std::string::npos);
  EXPECT_NE(thrown_message([] {
              FloorSampler({1, 0, 0, 0}, 8, 300);
            }).find("300"),
            std::string::npos);
}

}  // namespace
}  // namespace gp
