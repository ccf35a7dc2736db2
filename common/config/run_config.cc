#include "config/run_config.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "config/field_locator.h"
#include "config/sections.h"
#include "util/input_error.h"

namespace gp {
namespace {

// The top-level fields: run_id and seed; robots comes last, once the map
// and tasks it is checked against are known.
void load_run_fields(RunSetup& s, const FieldLocator& loc) {
  const proto::RunConfig& c = s.config;
  if (!c.run_id().empty()) {
    static const std::regex kId("[A-Za-z0-9_-]{1,64}");
    if (!std::regex_match(c.run_id(), kId)) {
      loc.fail("run_id", "use 1 to 64 of A-Z a-z 0-9 _ -, got '" + c.run_id() + "'");
    }
    s.run_id = c.run_id();
  }
  if (c.has_seed()) s.seed = c.seed();
}

void load_robots(RunSetup& s, const FieldLocator& loc) {
  const proto::RunConfig& c = s.config;
  if (s.robot_runners && loc.line("robots") == 0 && c.robots() == 0) {
    set_robots(s, s.robot_runners->team_size, s.config_path, 0);
  } else {
    if (loc.line("robots") == 0 && c.robots() == 0) {
      throw InputError(s.config_path, 0, "robots: required (the number of robots, at least 1)");
    }
    set_robots(s, static_cast<int>(std::min<uint32_t>(c.robots(), 1u << 30)), s.config_path,
               loc.line("robots"));
  }
}

}  // namespace

std::unique_ptr<TaskSource> RunSetup::make_tasks(uint64_t task_seed) const {
  if (robot_runners)
    return std::make_unique<FixedStartsTaskSource>(starts, robot_runners->agents_path);
  if (scenario) return std::make_unique<ScenarioTaskSource>(map, *scenario, robots, task_seed);
  return std::make_unique<RandomTaskSource>(map, robots, task_seed);
}

int max_robots(const RunSetup& setup) {
  if (setup.robot_runners) return setup.robot_runners->team_size;
  if (setup.scenario) return static_cast<int>(setup.scenario->entries.size());
  if (setup.map->largest_component() < 0) return 0;
  const int free =
      static_cast<int>(setup.map->component_nodes(setup.map->largest_component()).size());
  return free >= 2 ? free : 0;  // a lone robot still needs a goal apart from its start
}

namespace {

// What depends on the robot count: a Robot Runners problem's starts and task
// queue; a per-robot task file needs one line per robot and a queue at least
// one revealed task per robot.
void fit_lifelong_to_robots(RunSetup& s, const std::string& origin, int line) {
  if (s.robot_runners) {
    s.starts = robot_runners_starts(*s.robot_runners, *s.map, s.robots);
    // sim.lifelong.assigner was checked when the section loaded.
    const TaskAssigner assigner = parse_task_assigner(s.config.sim().lifelong().assigner())
                                      .value_or(TaskAssigner::kFirstCome);
    s.sim.lifelong_tasks = std::make_shared<const LifelongTasks>(
        robot_runners_queue(*s.robot_runners, *s.map, s.robots, assigner));
    return;
  }
  const LifelongTasks* t = s.sim.lifelong_tasks.get();
  if (!t) return;
  const int lines = static_cast<int>(t->sequences.size());
  if (t->kind == GoalSourceKind::kPerRobot && lines != s.robots) {
    throw InputError(origin, line,
                     "robots: " + std::to_string(s.robots) +
                         " robots, but the per-robot task file " + t->origin + " has " +
                         std::to_string(lines) + " goal sequences");
  }
  if (t->kind == GoalSourceKind::kQueue && t->open > 0 && t->open < s.robots) {
    throw InputError(origin, line,
                     "robots: " + std::to_string(s.robots) +
                         " robots, but sim.lifelong.reveal is " + std::to_string(t->open) +
                         "; reveal at least one task per robot");
  }
}

}  // namespace

void set_robots(RunSetup& setup, int robots, const std::string& origin, int line) {
  const std::string file = origin;
  if (robots < 1)
    throw InputError(file, line, "robots: must be at least 1, got " + std::to_string(robots));
  const int most = max_robots(setup);
  if (robots > most) {
    const std::string what =
        setup.robot_runners ? "the Robot Runners problem's teamSize is " + std::to_string(most)
        : setup.scenario
            ? "the scenario " + setup.scenario->path + " has " + std::to_string(most) + " rows"
            : "the largest connected component of " + setup.map_source + " has " +
                  std::to_string(most) + " usable free cells";
    throw InputError(file, line, "robots: " + std::to_string(robots) + " robots, but " + what);
  }
  setup.robots = robots;
  fit_lifelong_to_robots(setup, origin, line);
}

RunSetup parse_run_config(const std::string& text, const std::string& path) {
  RunSetup s;
  s.config_path = path;
  const FieldLocator loc = FieldLocator::parse(text, path, s.config);
  load_run_fields(s, loc);
  load_map_section(s, loc);
  load_tasks_section(s, loc);
  load_sim_section(s, loc);
  load_planner_section(s, loc);
  load_eval_section(s, loc);
  load_transport_section(s, loc);
  load_ppo_section(s, loc);
  load_actor_section(s, loc);
  load_imitation_section(s, loc);
  load_floors_section(s, loc);
  load_model_section(s, loc);
  load_robots(s, loc);
  return s;
}

RunSetup load_run_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open config file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_run_config(text.str(), path);
}

RunSetup load_training_config(const std::string& path) {
  RunSetup s = load_run_config(path);
  if (s.sim.goal_rule != GoalRule::kStay)
    throw InputError(path, s.sim_goal_rule_line,
                     "sim.goal_rule: training takes the \"stay\" rule only, got \"" +
                         std::string(to_string(s.sim.goal_rule)) +
                         "\" (use it with eval and plan)");
  if (s.floors && s.sim.lifelong_tasks)
    throw InputError(path, 0,
                     "sim.lifelong: training floors change every episode; goal cells and task "
                     "files belong to one map (use them with eval)");
  return s;
}

RunSetup setup_from_files(const std::string& map_path, const std::string& scen_path, int robots) {
  RunSetup s;
  std::string map_file = map_path;
  if (!scen_path.empty()) {
    Scenario scen = read_movingai_scen(scen_path);
    if (map_file.empty()) map_file = scenario_map_path(scen);
    s.scenario = std::move(scen);
  }
  if (map_file.empty())
    throw InputError("--map", 0, "give --map (and optionally --scen) or --config");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(map_file, ec)) {
    throw InputError(map_file, 0,
                     map_path.empty() ? "no such file (the map named by " + scen_path + ")"
                                      : "no such file (--map)");
  }
  s.map = std::make_shared<const GridMap>(read_movingai_map(map_file));
  s.map_source = map_file;
  if (s.scenario) validate_scenario(*s.scenario, *s.map);
  set_robots(s, robots, "--agents", 0);
  return s;
}

}  // namespace gp
