#pragma once
// MovingAI benchmark formats (Stern et al., SoCS 2019; movingai.com/benchmarks).
//
// .map: "type octile", "height H", "width W", "map", then H rows of W
// characters; H and W in 1..65536, W * H at most kMaxMapCells. '.', 'G',
// 'S' (swamp; a service point on Robot Runners maps) and 'E' (a Robot Runners
// emitter) are passable; '@', 'O', 'T' and 'W' (water, not walkable from
// land) are blocked. Anything else is rejected.
//
// .scen: "version 1" (or "version 1.0"), then rows of 9 tab-separated fields:
// bucket, map, map width, map height, start x, start y, goal x, goal y,
// optimal length (8-connected, so not the 4-connected distance).
//
// Every reader throws InputError with "file:line: reason" for malformed input.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp {

// 4096 x 4096 (the generator's largest floor; MovingAI's largest maps have
// a few million cells).
inline constexpr int64_t kMaxMapCells = int64_t{1} << 24;

// With `chars`, also the map's characters, row-major (width * height).
GridMap read_movingai_map(const std::string& path, std::string* chars = nullptr);
// `source` names the stream in error messages and becomes the map's name.
GridMap parse_movingai_map(std::istream& in, const std::string& source,
                           std::string* chars = nullptr);
// Stations are written as '.', obstacles as '@'.
void write_movingai_map(const GridMap& map, std::ostream& out);
void write_movingai_map(const GridMap& map, const std::string& path);

struct ScenarioEntry {
  int bucket = 0;
  std::string map_name;
  int map_width = 0;
  int map_height = 0;
  int start_x = 0;
  int start_y = 0;
  int goal_x = 0;
  int goal_y = 0;
  double optimal_length = 0.0;
  int line = 0;  // where the row is in its file
};

struct Scenario {
  std::string path;
  std::vector<ScenarioEntry> entries;
};

// Syntax only; check it against a map with validate_scenario.
Scenario read_movingai_scen(const std::string& path);
Scenario parse_movingai_scen(std::istream& in, const std::string& source);

// Checks every row against the map: sizes match, starts and goals lie on free
// cells, no two rows share a start or a goal, and every goal is reachable from
// its start. Throws InputError naming the row's line.
void validate_scenario(const Scenario& scen, const GridMap& map);

void write_movingai_scen(const Scenario& scen, std::ostream& out);

// The map a scenario names, resolved against the scenario's folder.
std::string scenario_map_path(const Scenario& scen);

}  // namespace gp
