// The floors section: training on a new floor every episode
// (floors/episode_floors.h reads the result).
#include <string>

#include "config/field_checks.h"
#include "config/sections.h"

namespace gp {
namespace {

void load_family_weights(const proto::FloorFamilyWeights& w, TrainingFloorsConfig& o,
                         const FieldLocator& loc) {
  const bool any = w.has_warehouse() || w.has_random() || w.has_rooms() || w.has_maze();
  if (!any) return;  // every family, equal weights
  const std::string f = "floors.families.";
  const auto weight = [&](bool has, double v, const char* name) {
    return has ? checked_real(loc, f + name, v, 0, 1e6, false, false) : 0.0;
  };
  o.family_weights = {weight(w.has_warehouse(), w.warehouse(), "warehouse"),
                      weight(w.has_random(), w.random(), "random"),
                      weight(w.has_rooms(), w.rooms(), "rooms"),
                      weight(w.has_maze(), w.maze(), "maze")};
  double sum = 0;
  for (double x : o.family_weights) sum += x;
  if (sum <= 0) loc.fail("floors.families", "at least one family needs a weight above 0");
}

void load_curriculum(const proto::DensityCurriculum& c, TrainingFloorsConfig& o,
                     const FieldLocator& loc) {
  const std::string f = "floors.curriculum.";
  o.curriculum = true;
  o.curriculum_start = o.min_density;
  if (c.has_start()) {
    o.curriculum_start =
        checked_real(loc, f + "start", c.start(), o.min_density, o.max_density, false, false);
  }
  if (c.has_step()) o.curriculum_step = checked_real(loc, f + "step", c.step(), 0, 1, true, false);
  if (c.has_advance_success()) {
    o.curriculum_success =
        checked_real(loc, f + "advance_success", c.advance_success(), 0, 100, true, false);
  }
  if (c.has_window()) o.curriculum_window = checked_uint(loc, f + "window", c.window());
}

}  // namespace

void load_floors_section(RunSetup& s, const FieldLocator& loc) {
  if (!s.config.has_floors()) return;
  const proto::TrainingFloors& p = s.config.floors();
  TrainingFloorsConfig o;
  const std::string f = "floors.";
  load_family_weights(p.families(), o, loc);
  if (p.has_min_size()) o.min_size = checked_uint(loc, f + "min_size", p.min_size());
  if (p.has_max_size()) o.max_size = checked_uint(loc, f + "max_size", p.max_size());
  if (o.max_size < o.min_size) {
    loc.fail(f + "max_size", "must be at least floors.min_size (" + std::to_string(o.min_size) +
                                 "), got " + std::to_string(o.max_size));
  }
  if (p.has_min_density())
    o.min_density = checked_real(loc, f + "min_density", p.min_density(), 0, 1, true, true);
  if (p.has_max_density())
    o.max_density = checked_real(loc, f + "max_density", p.max_density(), 0, 1, true, true);
  if (o.max_density < o.min_density) {
    loc.fail(f + (p.has_max_density() ? "max_density" : "min_density"),
             "max_density (" + config_number(o.max_density) + ") is below min_density (" +
                 config_number(o.min_density) + ")");
  }
  if (p.has_max_robots()) o.max_robots = checked_uint(loc, f + "max_robots", p.max_robots());
  if (p.has_curriculum()) load_curriculum(p.curriculum(), o, loc);
  if (p.has_lifelong_fraction()) {
    o.lifelong_fraction =
        checked_real(loc, f + "lifelong_fraction", p.lifelong_fraction(), 0, 1, false, false);
    if (o.lifelong_fraction > 0 && s.sim.lifelong_goals)
      loc.fail(f + "lifelong_fraction",
               "sim.lifelong_goals already makes every episode lifelong; set one of them");
  }
  s.floors = o;
}

}  // namespace gp
