// The map and tasks sections: a MovingAI map file or the warehouse
// generator's settings, and optionally a scenario file for the tasks.
#include "config/sections.h"

#include <memory>
#include <stdexcept>
#include <string>

#include "config/field_checks.h"
#include "warehouse/floor_families.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

WarehouseSpec warehouse_spec(const proto::WarehouseGenerator& g, const FieldLocator& loc) {
  const std::string p = "map.warehouse.";
  WarehouseSpec s;
  if (g.width() == 0) loc.fail(p + "width", "required (8..4096)");
  if (g.height() == 0) loc.fail(p + "height", "required (8..4096)");
  s.width = checked_uint(loc, p + "width", g.width());
  s.height = checked_uint(loc, p + "height", g.height());
  if (g.has_aisle_width()) s.aisle_width = checked_uint(loc, p + "aisle_width", g.aisle_width());
  s.cross_aisle_width = s.aisle_width;
  s.border_width = s.aisle_width;
  if (g.has_cross_aisle_width()) {
    s.cross_aisle_width = checked_uint(loc, p + "cross_aisle_width", g.cross_aisle_width());
  }
  if (g.has_shelf_depth()) s.shelf_depth = checked_uint(loc, p + "shelf_depth", g.shelf_depth());
  if (g.has_shelf_length()) {
    s.shelf_length = checked_uint(loc, p + "shelf_length", g.shelf_length());
  }
  if (g.has_border_width()) {
    s.border_width = checked_uint(loc, p + "border_width", g.border_width());
  }
  if (g.has_station_spacing()) {
    s.station_spacing = checked_uint(loc, p + "station_spacing", g.station_spacing());
  }
  if (g.has_shelf_gap_prob()) {
    if (!(g.shelf_gap_prob() >= 0.0 && g.shelf_gap_prob() < 1.0)) {
      loc.fail(p + "shelf_gap_prob",
               "must be in [0, 1), got " + std::to_string(g.shelf_gap_prob()));
    }
    s.shelf_gap_prob = g.shelf_gap_prob();
  }
  if (g.has_pillars()) s.pillars = checked_uint(loc, p + "pillars", g.pillars());
  if (g.has_seed()) s.seed = g.seed();
  return s;
}

GridMap family_floor(const proto::FamilyFloor& f, const FieldLocator& loc) {
  const std::string p = "map.floor.";
  FloorFamily family = FloorFamily::kWarehouse;
  bool known = false;
  std::string names;
  for (int k = 0; k < kNumFloorFamilies; ++k) {
    const auto candidate = static_cast<FloorFamily>(k);
    names += std::string(k ? ", " : "") + "\"" + floor_family_name(candidate) + "\"";
    if (f.family() == floor_family_name(candidate)) {
      family = candidate;
      known = true;
    }
  }
  if (!known) loc.fail(p + "family", "must be one of " + names + ", got \"" + f.family() + "\"");
  if (f.width() == 0) loc.fail(p + "width", "required (8..256)");
  if (f.height() == 0) loc.fail(p + "height", "required (8..256)");
  const int w = checked_uint(loc, p + "width", f.width());
  const int h = checked_uint(loc, p + "height", f.height());
  return generate_floor(family, w, h, f.seed());
}

}  // namespace

void load_map_section(RunSetup& s, const FieldLocator& loc) {
  const proto::MapSource& m = s.config.map();
  if (s.config.tasks().has_robot_runners()) {
    const std::string& problem = s.config.tasks().robot_runners().problem();
    if (problem.empty()) loc.fail("tasks.robot_runners.problem", "required (the problem's .json)");
    if (s.config.has_map())
      loc.fail("map", "leave it out: the Robot Runners problem names its map");
    const std::string path = resolve_path(s.config_path, problem);
    require_file(loc, "tasks.robot_runners.problem", path);
    s.robot_runners = read_robot_runners_problem(path);
    s.map = std::make_shared<const GridMap>(read_movingai_map(s.robot_runners->map_path));
    s.map_source = s.robot_runners->map_path;
    return;
  }
  switch (m.source_case()) {
    case proto::MapSource::kFile: {
      const std::string path = resolve_path(s.config_path, m.file());
      if (m.file().empty()) loc.fail("map.file", "empty path");
      require_file(loc, "map.file", path);
      s.map = std::make_shared<const GridMap>(read_movingai_map(path));
      s.map_source = path;
      break;
    }
    case proto::MapSource::kWarehouse: {
      const WarehouseSpec spec = warehouse_spec(m.warehouse(), loc);
      try {
        s.map = std::make_shared<const GridMap>(generate_warehouse(spec));
      } catch (const std::invalid_argument& e) {
        loc.fail("map.warehouse", e.what());
      }
      s.map_source = spec.describe();
      break;
    }
    case proto::MapSource::kFloor:
      s.map = std::make_shared<const GridMap>(family_floor(m.floor(), loc));
      s.map_source = s.map->name();
      break;
    case proto::MapSource::SOURCE_NOT_SET:
      loc.fail("map", s.config.has_map()
                          ? "give 'file', 'warehouse { ... }' or 'floor { ... }'"
                          : "required: map { file: \"x.map\" }, map { warehouse { ... } } or "
                            "map { floor { ... } }");
  }
}

void load_tasks_section(RunSetup& s, const FieldLocator& loc) {
  const proto::TaskSource& t = s.config.tasks();
  if (t.source_case() != proto::TaskSource::kScenario) return;
  const std::string path = resolve_path(s.config_path, t.scenario().file());
  if (t.scenario().file().empty()) loc.fail("tasks.scenario.file", "required");
  require_file(loc, "tasks.scenario.file", path);
  Scenario scen = read_movingai_scen(path);
  validate_scenario(scen, *s.map);
  s.scenario = std::move(scen);
}

}  // namespace gp
