#include "warehouse/movingai.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <ostream>
#include <sstream>
#include <unordered_map>

#include "util/input_error.h"
#include "warehouse/text_input.h"

namespace gp {
namespace {

// Reads "<keyword> <positive int>" header lines.
int read_size_line(std::istream& in, const std::string& source, int& line_no,
                   const std::string& keyword) {
  std::string line;
  if (!read_line(in, line, line_no)) {
    throw InputError(source, line_no + 1, "missing '" + keyword + " N' header line");
  }
  std::istringstream fields(line);
  std::string word, number, extra;
  fields >> word >> number;
  int value = 0;
  if (word != keyword || !parse_int(number, value) || (fields >> extra)) {
    throw InputError(source, line_no, "expected '" + keyword + " N', got '" + line + "'");
  }
  if (value <= 0 || value > 65536) {
    throw InputError(source, line_no, keyword + " must be in 1..65536, got " + number);
  }
  return value;
}

}  // namespace

GridMap read_movingai_map(const std::string& path, std::string* chars) {
  auto in = open_for_reading(path);
  return parse_movingai_map(in, path, chars);
}

GridMap parse_movingai_map(std::istream& in, const std::string& source, std::string* chars) {
  int line_no = 0;
  std::string line;
  if (!read_line(in, line, line_no))
    throw InputError(source, 1, "empty file, expected 'type octile'");
  {
    std::istringstream fields(line);
    std::string word, type, extra;
    fields >> word >> type;
    if (word != "type" || type.empty() || (fields >> extra)) {
      throw InputError(source, line_no, "expected 'type octile', got '" + line + "'");
    }
    if (type != "octile") {
      throw InputError(source, line_no, "unsupported map type '" + type + "' (only octile)");
    }
  }
  const int height = read_size_line(in, source, line_no, "height");
  const int width = read_size_line(in, source, line_no, "width");
  // The header alone must not make us allocate gigabytes (65536 x 65536).
  const int64_t num_cells = int64_t{height} * width;
  if (num_cells > kMaxMapCells) {
    throw InputError(source, line_no,
                     "width " + std::to_string(width) + " x height " + std::to_string(height) +
                         " = " + std::to_string(num_cells) + " cells, at most " +
                         std::to_string(kMaxMapCells));
  }
  if (!read_line(in, line, line_no)) {
    throw InputError(source, line_no + 1, "missing 'map' line after the header");
  }
  if (line != "map") throw InputError(source, line_no, "expected 'map', got '" + line + "'");
  std::vector<Cell> cells;
  cells.reserve(static_cast<size_t>(width) * static_cast<size_t>(height));
  if (chars) chars->clear();
  for (int y = 0; y < height; ++y) {
    if (!read_line(in, line, line_no)) {
      throw InputError(
          source, line_no + 1,
          "map has " + std::to_string(y) + " rows, header says height " + std::to_string(height));
    }
    if (static_cast<int>(line.size()) != width) {
      throw InputError(source, line_no,
                       "row " + std::to_string(y) + " has " + std::to_string(line.size()) +
                           " characters, header says width " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      switch (line[x]) {
        case '.':
        case 'G':
        case 'S':
        case 'E':
          cells.push_back(Cell::kFree);
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          cells.push_back(Cell::kObstacle);
          break;
        default:
          throw InputError(source, line_no,
                           "unknown map character " + printable(line[x]) +
                               " at x=" + std::to_string(x) + " (allowed: . G S E @ O T W)");
      }
    }
    if (chars) chars->append(line);
  }
  while (read_line(in, line, line_no)) {
    if (line.find_first_not_of(" \t") != std::string::npos) {
      throw InputError(
          source, line_no,
          "extra content after the " + std::to_string(height) + " map rows the header declares");
    }
  }
  return GridMap(width, height, std::move(cells), source);
}

void write_movingai_map(const GridMap& map, std::ostream& out) {
  out << "type octile\nheight " << map.height() << "\nwidth " << map.width() << "\nmap\n";
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) out << (map.is_free(x, y) ? '.' : '@');
    out << '\n';
  }
}

void write_movingai_map(const GridMap& map, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path, 0, "cannot create file: " + std::string(std::strerror(errno)));
  write_movingai_map(map, out);
  if (!out.flush()) throw InputError(path, 0, "write failed");
}

Scenario read_movingai_scen(const std::string& path) {
  auto in = open_for_reading(path);
  return parse_movingai_scen(in, path);
}

Scenario parse_movingai_scen(std::istream& in, const std::string& source) {
  Scenario scen;
  scen.path = source;
  int line_no = 0;
  std::string line;
  if (!read_line(in, line, line_no))
    throw InputError(source, 1, "empty file, expected 'version 1'");
  {
    std::istringstream fields(line);
    std::string word, version, extra;
    fields >> word >> version;
    double v = 0;
    if (word != "version" || !parse_double(version, v) || (fields >> extra)) {
      throw InputError(source, line_no, "expected 'version 1', got '" + line + "'");
    }
    if (v != 1.0) throw InputError(source, line_no, "unsupported scenario version " + version);
  }
  while (read_line(in, line, line_no)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> f;
    size_t begin = 0;
    while (true) {
      const size_t tab = line.find('\t', begin);
      f.push_back(line.substr(begin, tab - begin));
      if (tab == std::string::npos) break;
      begin = tab + 1;
    }
    if (f.size() != 9) {
      throw InputError(source, line_no,
                       "expected 9 tab-separated fields, got " + std::to_string(f.size()));
    }
    ScenarioEntry e;
    e.line = line_no;
    e.map_name = f[1];
    static const char* const kNames[] = {"bucket",  "map",     "map width", "map height",
                                         "start x", "start y", "goal x",    "goal y"};
    int* const ints[] = {&e.bucket,  nullptr,    &e.map_width, &e.map_height,
                         &e.start_x, &e.start_y, &e.goal_x,    &e.goal_y};
    for (int i = 0; i < 8; ++i) {
      if (ints[i] && !parse_int(f[i], *ints[i])) {
        throw InputError(source, line_no,
                         std::string("field ") + kNames[i] + ": not an integer: '" + f[i] + "'");
      }
    }
    if (!parse_double(f[8], e.optimal_length)) {
      throw InputError(source, line_no, "field optimal length: not a number: '" + f[8] + "'");
    }
    if (e.map_name.empty()) throw InputError(source, line_no, "field map: empty");
    scen.entries.push_back(std::move(e));
  }
  if (scen.entries.empty()) throw InputError(source, line_no, "scenario has no rows");
  return scen;
}

void validate_scenario(const Scenario& scen, const GridMap& map) {
  std::unordered_map<int, int> start_line, goal_line;  // node -> line of first use
  for (const ScenarioEntry& e : scen.entries) {
    const auto fail = [&](const std::string& reason) {
      throw InputError(scen.path, e.line, reason);
    };
    if (e.map_width != map.width() || e.map_height != map.height()) {
      fail("size mismatch: row says " + std::to_string(e.map_width) + "x" +
           std::to_string(e.map_height) + ", map " + map.name() + " is " +
           std::to_string(map.width()) + "x" + std::to_string(map.height()));
    }
    const auto check_cell = [&](const char* what, int x, int y) {
      const std::string at =
          std::string(what) + " (" + std::to_string(x) + "," + std::to_string(y) + ")";
      if (!map.in_bounds(x, y)) fail(at + " is off the map");
      if (!map.is_free(x, y)) fail(at + " is on an obstacle");
      return map.node_at(x, y);
    };
    const int s = check_cell("start", e.start_x, e.start_y);
    const int g = check_cell("goal", e.goal_x, e.goal_y);
    if (auto [it, fresh] = start_line.emplace(s, e.line); !fresh) {
      fail("duplicate start (" + std::to_string(e.start_x) + "," + std::to_string(e.start_y) +
           "), also on line " + std::to_string(it->second));
    }
    if (auto [it, fresh] = goal_line.emplace(g, e.line); !fresh) {
      fail("duplicate goal (" + std::to_string(e.goal_x) + "," + std::to_string(e.goal_y) +
           "), also on line " + std::to_string(it->second));
    }
    if (map.component_of(s) != map.component_of(g)) {
      fail("goal (" + std::to_string(e.goal_x) + "," + std::to_string(e.goal_y) +
           ") is unreachable from start (" + std::to_string(e.start_x) + "," +
           std::to_string(e.start_y) + ")");
    }
  }
}

void write_movingai_scen(const Scenario& scen, std::ostream& out) {
  out << "version 1\n";
  char length[32];
  for (const ScenarioEntry& e : scen.entries) {
    std::snprintf(length, sizeof length, "%.8f", e.optimal_length);
    out << e.bucket << '\t' << e.map_name << '\t' << e.map_width << '\t' << e.map_height << '\t'
        << e.start_x << '\t' << e.start_y << '\t' << e.goal_x << '\t' << e.goal_y << '\t' << length
        << '\n';
  }
}

std::string scenario_map_path(const Scenario& scen) {
  if (scen.entries.empty()) return {};
  const std::filesystem::path dir = std::filesystem::path(scen.path).parent_path();
  return (dir / scen.entries.front().map_name).string();
}

}  // namespace gp
