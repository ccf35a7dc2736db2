// MovingAI .map / .scen reader and writer: every benchmark file in
// GRAPHPROX_DATA_DIR, round trips, and one test per kind of malformed input.

#include "warehouse/movingai.h"

#include <gtest/gtest.h>

#include <stdlib.h>
#include "test_support.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "util/input_error.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

const fs::path kDataDir = GRAPHPROX_DATA_DIR;

// What data/mapf-benchmark/README.md says about its files.
struct MapFacts {
  int width, height, free_cells;
};
const std::map<std::string, MapFacts> kReadmeMaps = {
    {"warehouse-10-20-10-2-1.map", {161, 63, 5699}},
    // "32x32, 20% random obstacles": 205 of the 1024 cells are blocked.
    {"random-32-32-20.map", {32, 32, 819}},
};
const std::map<std::string, int> kReadmeScenRows = {
    {"warehouse-10-20-10-2-1-random-1.scen", 1000}, {"warehouse-10-20-10-2-1-random-2.scen", 1000},
    {"warehouse-10-20-10-2-1-random-3.scen", 1000}, {"warehouse-10-20-10-2-1-random-4.scen", 1000},
    {"warehouse-10-20-10-2-1-random-5.scen", 1000}, {"random-32-32-20-random-1.scen", 409},
};

std::vector<fs::path> data_files(const std::string& extension) {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(kDataDir)) {
    if (entry.is_regular_file() && entry.path().extension() == extension) {
      out.push_back(entry.path());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Runs `f`, which must throw InputError; returns it (or fails the test).

// The error must read "<source>:<line>: ..." and mention `reason`.
void expect_error_at(const InputError& e, const std::string& source, int line,
                     const std::string& reason) {
  const std::string what = e.what();
  const std::string prefix = source + ":" + std::to_string(line) + ": ";
  EXPECT_EQ(what.rfind(prefix, 0), 0u)
      << "message '" << what << "' should start with '" << prefix << "'";
  EXPECT_EQ(e.file(), source);
  EXPECT_EQ(e.line(), line) << what;
  EXPECT_NE(what.find(reason), std::string::npos)
      << "message '" << what << "' should mention '" << reason << "'";
}

void expect_map_error(const std::string& text, int line, const std::string& reason) {
  std::istringstream in(text);
  expect_error_at(test::expect_input_error([&] { parse_movingai_map(in, "bad.map"); }), "bad.map",
                  line, reason);
}

void expect_scen_error(const std::string& text, int line, const std::string& reason) {
  std::istringstream in(text);
  expect_error_at(test::expect_input_error([&] { parse_movingai_scen(in, "bad.scen"); }),
                  "bad.scen", line, reason);
}

GridMap map_from_text(const std::string& text, const std::string& name = "test.map") {
  std::istringstream in(text);
  return parse_movingai_map(in, name);
}

Scenario scen_from_text(const std::string& text, const std::string& name = "test.scen") {
  std::istringstream in(text);
  return parse_movingai_scen(in, name);
}

// Runs validate_scenario for a scenario text against a map text; the error
// must name the scenario and the given line.
void expect_validation_error(const std::string& map_text, const std::string& scen_text, int line,
                             const std::string& reason) {
  const GridMap map = map_from_text(map_text);
  const Scenario scen = scen_from_text(scen_text, "bad.scen");
  expect_error_at(test::expect_input_error([&] { validate_scenario(scen, map); }), "bad.scen", line,
                  reason);
}

// A scenario row in the file format (tab separated).
std::string row(int sx, int sy, int gx, int gy, int w = 4, int h = 3) {
  std::ostringstream out;
  out << "0\ttest.map\t" << w << '\t' << h << '\t' << sx << '\t' << sy << '\t' << gx << '\t' << gy
      << "\t1.0\n";
  return out.str();
}

// 4x3 with one obstacle at (1,1):
//   ....
//   .@..
//   ....
const std::string kSmallMap = "type octile\nheight 3\nwidth 4\nmap\n....\n.@..\n....\n";

// A unique temporary folder per test, removed afterwards.
class MovingAiFiles : public test::TempDirTest {
 protected:
};

// ---------------------------------------------------------------- the benchmark files

TEST(MovingAiBenchmark, DataFolderHasMapsAndScenarios) {
  ASSERT_TRUE(fs::is_directory(kDataDir)) << kDataDir << " is missing";
  EXPECT_FALSE(data_files(".map").empty()) << "no .map files in " << kDataDir;
  EXPECT_FALSE(data_files(".scen").empty()) << "no .scen files in " << kDataDir;
  // Every file the README describes is present.
  for (const auto& [name, facts] : kReadmeMaps) EXPECT_TRUE(fs::exists(kDataDir / name)) << name;
  for (const auto& [name, rows] : kReadmeScenRows) EXPECT_TRUE(fs::exists(kDataDir / name)) << name;
}

TEST(MovingAiBenchmark, EveryMapReadsAndMatchesTheReadme) {
  ASSERT_TRUE(fs::is_directory(kDataDir)) << kDataDir << " is missing";
  const auto maps = data_files(".map");
  ASSERT_FALSE(maps.empty());
  for (const fs::path& p : maps) {
    SCOPED_TRACE(p.string());
    const GridMap m = read_movingai_map(p.string());
    EXPECT_EQ(m.name(), p.string());
    EXPECT_GT(m.width(), 0);
    EXPECT_GT(m.height(), 0);
    EXPECT_GT(m.num_nodes(), 0);
    EXPECT_LE(m.num_nodes(), m.num_cells());
    int free = 0;
    for (int y = 0; y < m.height(); ++y) {
      for (int x = 0; x < m.width(); ++x) free += m.is_free(x, y);
    }
    EXPECT_EQ(free, m.num_nodes());
    const auto facts = kReadmeMaps.find(p.filename().string());
    if (facts != kReadmeMaps.end()) {
      EXPECT_EQ(m.width(), facts->second.width);
      EXPECT_EQ(m.height(), facts->second.height);
      EXPECT_EQ(m.num_nodes(), facts->second.free_cells);
    }
  }
}

TEST(MovingAiBenchmark, EveryScenarioReadsAndValidatesAgainstItsMap) {
  ASSERT_TRUE(fs::is_directory(kDataDir)) << kDataDir << " is missing";
  const auto scens = data_files(".scen");
  ASSERT_FALSE(scens.empty());
  std::map<std::string, GridMap> maps;
  for (const fs::path& p : scens) {
    SCOPED_TRACE(p.string());
    const Scenario s = read_movingai_scen(p.string());
    EXPECT_EQ(s.path, p.string());
    ASSERT_FALSE(s.entries.empty());
    const auto rows = kReadmeScenRows.find(p.filename().string());
    if (rows != kReadmeScenRows.end()) {
      EXPECT_EQ(static_cast<int>(s.entries.size()), rows->second);
    }
    // Rows are numbered by their line in the file, after the version line.
    EXPECT_EQ(s.entries.front().line, 2);
    EXPECT_EQ(s.entries.back().line, static_cast<int>(s.entries.size()) + 1);
    const std::string map_path = scenario_map_path(s);
    EXPECT_EQ(fs::path(map_path).parent_path(), p.parent_path());
    ASSERT_TRUE(fs::exists(map_path)) << "the scenario names " << map_path;
    auto it = maps.find(map_path);
    if (it == maps.end()) it = maps.emplace(map_path, read_movingai_map(map_path)).first;
    const GridMap& m = it->second;
    for (const ScenarioEntry& e : s.entries) {
      ASSERT_EQ(e.map_width, m.width()) << "line " << e.line;
      ASSERT_EQ(e.map_height, m.height()) << "line " << e.line;
      ASSERT_GT(e.optimal_length, 0.0) << "line " << e.line;
    }
    EXPECT_NO_THROW(validate_scenario(s, m));
  }
}

TEST(MovingAiBenchmark, FirstRowOfAScenarioIsParsedFieldByField) {
  const Scenario s =
      read_movingai_scen((kDataDir / "warehouse-10-20-10-2-1-random-1.scen").string());
  ASSERT_FALSE(s.entries.empty());
  const ScenarioEntry& e = s.entries.front();
  EXPECT_EQ(e.bucket, 40);
  EXPECT_EQ(e.map_name, "warehouse-10-20-10-2-1.map");
  EXPECT_EQ(e.map_width, 161);
  EXPECT_EQ(e.map_height, 63);
  EXPECT_EQ(e.start_x, 143);
  EXPECT_EQ(e.start_y, 57);
  EXPECT_EQ(e.goal_x, 10);
  EXPECT_EQ(e.goal_y, 16);
  EXPECT_DOUBLE_EQ(e.optimal_length, 160.52691193);
}

// ---------------------------------------------------------------- parsing details

TEST(MovingAiMap, CellsAndCoordinates) {
  const GridMap m = map_from_text("type octile\nheight 2\nwidth 5\nmap\n.G@OT\nSW...\n");
  EXPECT_EQ(m.width(), 5);
  EXPECT_EQ(m.height(), 2);
  EXPECT_EQ(m.name(), "test.map");
  // '.', 'G' and 'S' are passable; '@', 'O', 'T' and 'W' are blocked.
  const bool expected_free[2][5] = {{true, true, false, false, false},
                                    {true, false, true, true, true}};
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 5; ++x) EXPECT_EQ(m.is_free(x, y), expected_free[y][x]) << x << "," << y;
  }
  EXPECT_EQ(m.num_nodes(), 6);
}

TEST(MovingAiMap, AcceptsWindowsLineEndingsAndTrailingBlankLines) {
  const GridMap m =
      map_from_text("type octile\r\nheight 2\r\nwidth 3\r\nmap\r\n..@\r\n...\r\n\n\n");
  EXPECT_EQ(m.width(), 3);
  EXPECT_EQ(m.height(), 2);
  EXPECT_EQ(m.num_nodes(), 5);
}

TEST(MovingAiScen, AcceptsVersionOnePointZeroAndSkipsBlankLines) {
  const Scenario s = scen_from_text("version 1.0\n" + row(0, 0, 3, 2) + "\n" + row(2, 0, 0, 2));
  ASSERT_EQ(s.entries.size(), 2u);
  EXPECT_EQ(s.entries[0].line, 2);
  EXPECT_EQ(s.entries[1].line, 4);
  EXPECT_EQ(s.entries[1].start_x, 2);
  EXPECT_EQ(s.entries[1].goal_y, 2);
}

// ---------------------------------------------------------------- round trips

void expect_same_cells(const GridMap& a, const GridMap& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      ASSERT_EQ(a.is_free(x, y), b.is_free(x, y)) << "cell " << x << "," << y;
    }
  }
}

TEST_F(MovingAiFiles, MapRoundTripThroughAFile) {
  for (const fs::path& p : data_files(".map")) {
    SCOPED_TRACE(p.string());
    const GridMap original = read_movingai_map(p.string());
    const std::string copy = (dir_ / p.filename()).string();
    write_movingai_map(original, copy);
    const GridMap again = read_movingai_map(copy);
    expect_same_cells(original, again);
    EXPECT_EQ(again.name(), copy);
  }
}

TEST(MovingAiMap, GeneratedWarehouseRoundTripsThroughAStream) {
  WarehouseSpec spec;
  spec.width = 40;
  spec.height = 30;
  const GridMap original = generate_warehouse(spec);
  std::stringstream buf;
  write_movingai_map(original, buf);
  const GridMap again = parse_movingai_map(buf, "generated.map");
  // Stations are written as plain free cells, so the free-cell layout is what survives.
  expect_same_cells(original, again);
}

TEST(MovingAiScen, RoundTripKeepsEveryField) {
  for (const fs::path& p : data_files(".scen")) {
    SCOPED_TRACE(p.string());
    const Scenario original = read_movingai_scen(p.string());
    std::stringstream buf;
    write_movingai_scen(original, buf);
    const Scenario again = parse_movingai_scen(buf, "copy.scen");
    EXPECT_EQ(again.path, "copy.scen");
    ASSERT_EQ(again.entries.size(), original.entries.size());
    for (size_t i = 0; i < original.entries.size(); ++i) {
      const ScenarioEntry& a = original.entries[i];
      const ScenarioEntry& b = again.entries[i];
      ASSERT_EQ(a.bucket, b.bucket) << "row " << i;
      ASSERT_EQ(a.map_name, b.map_name) << "row " << i;
      ASSERT_EQ(a.map_width, b.map_width) << "row " << i;
      ASSERT_EQ(a.map_height, b.map_height) << "row " << i;
      ASSERT_EQ(a.start_x, b.start_x) << "row " << i;
      ASSERT_EQ(a.start_y, b.start_y) << "row " << i;
      ASSERT_EQ(a.goal_x, b.goal_x) << "row " << i;
      ASSERT_EQ(a.goal_y, b.goal_y) << "row " << i;
      ASSERT_NEAR(a.optimal_length, b.optimal_length, 1e-8) << "row " << i;
      ASSERT_EQ(b.line, static_cast<int>(i) + 2);
    }
  }
}

// ---------------------------------------------------------------- malformed maps

TEST(MovingAiMapErrors, RaggedRow) {
  expect_map_error("type octile\nheight 3\nwidth 4\nmap\n....\n...\n....\n", 6,
                   "row 1 has 3 characters, header says width 4");
  expect_map_error("type octile\nheight 2\nwidth 4\nmap\n....\n.....\n", 6,
                   "row 1 has 5 characters");
}

TEST(MovingAiMapErrors, UnknownCharacter) {
  expect_map_error("type octile\nheight 2\nwidth 3\nmap\n...\n.X.\n", 6,
                   "unknown map character 'X' at x=1");
  expect_map_error("type octile\nheight 1\nwidth 3\nmap\n.\t.\n", 5, "unknown map character '\\t'");
}

TEST(MovingAiMapErrors, BadTypeLine) {
  expect_map_error("", 1, "empty file");
  expect_map_error("tipe octile\nheight 1\nwidth 1\nmap\n.\n", 1, "expected 'type octile'");
  expect_map_error("type\nheight 1\nwidth 1\nmap\n.\n", 1, "expected 'type octile'");
  expect_map_error("type hex\nheight 1\nwidth 1\nmap\n.\n", 1, "unsupported map type 'hex'");
}

TEST(MovingAiMapErrors, BadHeightLine) {
  expect_map_error("type octile\n", 2, "missing 'height N'");
  expect_map_error("type octile\nheigth 2\nwidth 1\nmap\n.\n.\n", 2, "expected 'height N'");
  expect_map_error("type octile\nheight two\nwidth 1\nmap\n.\n.\n", 2, "expected 'height N'");
  expect_map_error("type octile\nheight 2 3\nwidth 1\nmap\n.\n.\n", 2, "expected 'height N'");
  expect_map_error("type octile\nheight 0\nwidth 1\nmap\n", 2, "height must be in 1..65536");
  expect_map_error("type octile\nheight -3\nwidth 1\nmap\n", 2, "height must be in 1..65536");
}

TEST(MovingAiMapErrors, BadWidthLine) {
  expect_map_error("type octile\nheight 1\n", 3, "missing 'width N'");
  expect_map_error("type octile\nheight 1\nwidht 1\nmap\n.\n", 3, "expected 'width N'");
  expect_map_error("type octile\nheight 1\nwidth 1.5\nmap\n.\n", 3, "expected 'width N'");
  expect_map_error("type octile\nheight 1\nwidth 0\nmap\n", 3, "width must be in 1..65536");
  // Height and width in the wrong order.
  expect_map_error("type octile\nwidth 1\nheight 1\nmap\n.\n", 2, "expected 'height N'");
}

// Found by fuzz/fuzz_map: a header of 65536 x 65536 made the reader reserve
// 4 GiB before reading a row.
TEST(MovingAiMapErrors, HeaderAboveTheCellLimit) {
  expect_map_error("type octile\nheight 65536\nwidth 65536\nmap\n.\n", 3,
                   "width 65536 x height 65536 = 4294967296 cells, at most 16777216");
  expect_map_error("type octile\nheight 4097\nwidth 4096\nmap\n", 3, "at most 16777216");
  // At the limit the header is fine: the missing rows are the error.
  expect_map_error("type octile\nheight 1\nwidth 65536\nmap\n", 5, "map has 0 rows");
  expect_map_error("type octile\nheight 4096\nwidth 4096\nmap\n", 5, "map has 0 rows");
}

TEST(MovingAiMapErrors, BadMapLine) {
  expect_map_error("type octile\nheight 1\nwidth 1\nmaps\n.\n", 4, "expected 'map'");
  expect_map_error("type octile\nheight 1\nwidth 1\n.\n", 4, "expected 'map'");
  // The file ends where the 'map' line should be: the error points at line 4.
  expect_map_error("type octile\nheight 1\nwidth 1\n", 4, "'map'");
}

TEST(MovingAiMapErrors, FewerRowsThanHeight) {
  expect_map_error("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", 7,
                   "map has 2 rows, header says height 3");
  expect_map_error("type octile\nheight 1\nwidth 2\nmap\n", 5,
                   "map has 0 rows, header says height 1");
}

TEST(MovingAiMapErrors, MoreRowsThanHeight) {
  expect_map_error("type octile\nheight 2\nwidth 2\nmap\n..\n..\n..\n", 7,
                   "extra content after the 2 map rows");
  expect_map_error("type octile\nheight 1\nwidth 2\nmap\n..\n\n.@\n", 7, "extra content");
}

TEST_F(MovingAiFiles, MapFileErrorsNameThePath) {
  const std::string path = write("ragged.map", "type octile\nheight 2\nwidth 2\nmap\n..\n.\n");
  expect_error_at(test::expect_input_error([&] { read_movingai_map(path); }), path, 6,
                  "row 1 has 1 characters");
  const std::string missing = (dir_ / "missing.map").string();
  const InputError e = test::expect_input_error([&] { read_movingai_map(missing); });
  EXPECT_EQ(e.file(), missing);
  EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------- malformed scenarios

TEST(MovingAiScenErrors, BadVersionLine) {
  expect_scen_error("", 1, "empty file");
  expect_scen_error("version 2\n" + row(0, 0, 1, 0), 1, "unsupported scenario version 2");
  expect_scen_error("versoin 1\n" + row(0, 0, 1, 0), 1, "expected 'version 1'");
  expect_scen_error("version one\n" + row(0, 0, 1, 0), 1, "expected 'version 1'");
  expect_scen_error("version 1 extra\n" + row(0, 0, 1, 0), 1, "expected 'version 1'");
  expect_scen_error(row(0, 0, 1, 0), 1, "expected 'version 1'");  // no version line at all
}

TEST(MovingAiScenErrors, WrongFieldCount) {
  expect_scen_error("version 1\n" + row(0, 0, 1, 0) + "0\ttest.map\t4\t3\t0\t0\t1\t0\n", 3,
                    "expected 9 tab-separated fields, got 8");
  expect_scen_error("version 1\n0\ttest.map\t4\t3\t0\t0\t1\t0\t1.0\t7\n", 2,
                    "expected 9 tab-separated fields, got 10");
  // Spaces are not field separators.
  expect_scen_error("version 1\n0 test.map 4 3 0 0 1 0 1.0\n", 2,
                    "expected 9 tab-separated fields, got 1");
}

TEST(MovingAiScenErrors, NonIntegerField) {
  expect_scen_error("version 1\n0\ttest.map\t4\t3\tx\t0\t1\t0\t1.0\n", 2,
                    "field start x: not an integer: 'x'");
  expect_scen_error("version 1\n" + row(0, 0, 1, 0) + "0\ttest.map\t4\t3\t0\t0\t1\t2.5\t1.0\n", 3,
                    "field goal y: not an integer: '2.5'");
  expect_scen_error("version 1\nb\ttest.map\t4\t3\t0\t0\t1\t0\t1.0\n", 2, "field bucket");
  expect_scen_error("version 1\n0\ttest.map\t\t3\t0\t0\t1\t0\t1.0\n", 2, "field map width");
  expect_scen_error("version 1\n0\ttest.map\t4\t3\t0\t0\t1\t0\tlong\n", 2,
                    "field optimal length: not a number");
  expect_scen_error("version 1\n0\t\t4\t3\t0\t0\t1\t0\t1.0\n", 2, "field map: empty");
}

TEST(MovingAiScenErrors, NoRows) { expect_scen_error("version 1\n\n", 2, "no rows"); }

TEST(MovingAiScenValidation, SmallScenarioIsValid) {
  const GridMap m = map_from_text(kSmallMap);
  const Scenario s = scen_from_text("version 1\n" + row(0, 0, 3, 2) + row(3, 0, 0, 2));
  EXPECT_NO_THROW(validate_scenario(s, m));
}

TEST(MovingAiScenValidation, SizeMismatch) {
  expect_validation_error(kSmallMap, "version 1\n" + row(0, 0, 3, 2) + row(1, 0, 2, 2, 5, 3), 3,
                          "size mismatch: row says 5x3");
  expect_validation_error(kSmallMap, "version 1\n" + row(0, 0, 3, 2, 4, 4), 2, "size mismatch");
}

TEST(MovingAiScenValidation, StartOrGoalOnAnObstacle) {
  expect_validation_error(kSmallMap, "version 1\n" + row(0, 0, 3, 2) + row(1, 1, 2, 2), 3,
                          "start (1,1) is on an obstacle");
  expect_validation_error(kSmallMap, "version 1\n" + row(0, 0, 1, 1), 2,
                          "goal (1,1) is on an obstacle");
}

TEST(MovingAiScenValidation, OffTheMap) {
  expect_validation_error(kSmallMap, "version 1\n" + row(4, 0, 0, 0), 2,
                          "start (4,0) is off the map");
  expect_validation_error(kSmallMap, "version 1\n" + row(0, 0, 0, 3), 2,
                          "goal (0,3) is off the map");
  expect_validation_error(kSmallMap, "version 1\n" + row(-1, 0, 0, 0), 2,
                          "start (-1,0) is off the map");
}

TEST(MovingAiScenValidation, DuplicateStarts) {
  expect_validation_error(kSmallMap,
                          "version 1\n" + row(0, 0, 3, 2) + row(2, 0, 0, 2) + row(0, 0, 3, 1), 4,
                          "duplicate start (0,0), also on line 2");
}

TEST(MovingAiScenValidation, DuplicateGoals) {
  expect_validation_error(kSmallMap, "version 1\n" + row(0, 0, 3, 2) + row(2, 0, 3, 2), 3,
                          "duplicate goal (3,2), also on line 2");
}

TEST(MovingAiScenValidation, UnreachableGoal) {
  // A wall splits the map into a left and a right component.
  const std::string two_parts = "type octile\nheight 3\nwidth 4\nmap\n.@..\n.@..\n.@..\n";
  expect_validation_error(two_parts, "version 1\n" + row(2, 0, 3, 2) + row(0, 0, 2, 2), 3,
                          "goal (2,2) is unreachable from start (0,0)");
}

TEST_F(MovingAiFiles, ScenarioFileErrorsNameThePath) {
  const std::string path = write("bad.scen", "version 1\n" + row(0, 0, 3, 2) + "0\tx\n");
  expect_error_at(test::expect_input_error([&] { read_movingai_scen(path); }), path, 3,
                  "expected 9 tab-separated fields, got 2");
  const std::string map_path = write("test.map", kSmallMap);
  const std::string good = write("ok.scen", "version 1\n" + row(0, 0, 3, 2) + row(1, 1, 3, 0));
  const Scenario s = read_movingai_scen(good);
  EXPECT_EQ(scenario_map_path(s), map_path);
  const GridMap m = read_movingai_map(scenario_map_path(s));
  expect_error_at(test::expect_input_error([&] { validate_scenario(s, m); }), good, 3,
                  "start (1,1) is on an obstacle");
}

}  // namespace
}  // namespace gp
