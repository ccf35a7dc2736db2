// The sim section: episode length, lifelong goals, the goal rule and the
// reward weights.
#include "config/sections.h"

#include <cmath>
#include <string>

#include "config/field_checks.h"
#include "warehouse/lifelong_tasks.h"

namespace gp {
namespace {

float checked_weight(const FieldLocator& loc, const std::string& field, double v) {
  if (!std::isfinite(v) || std::abs(v) > 1e6) {
    loc.fail(field, "must be a finite number of magnitude at most 1e6, got " + std::to_string(v));
  }
  return static_cast<float>(v);
}

void load_reward(const proto::RewardWeights& r, RewardWeights& out, const FieldLocator& loc) {
  if (r.has_step()) out.step = checked_weight(loc, "sim.reward.step", r.step());
  if (r.has_goal()) out.goal = checked_weight(loc, "sim.reward.goal", r.goal());
  if (r.has_collision()) out.collision = checked_weight(loc, "sim.reward.collision", r.collision());
  if (r.has_progress()) out.progress = checked_weight(loc, "sim.reward.progress", r.progress());
  if (r.has_progress_around_parked()) out.progress_around_parked = r.progress_around_parked();
  if (r.has_wall()) out.wall = checked_weight(loc, "sim.reward.wall", r.wall());
}

TaskAssigner assigner_of(const proto::LifelongGoals& l, const FieldLocator& loc) {
  if (!l.has_assigner()) return TaskAssigner::kFirstCome;
  if (const std::optional<TaskAssigner> a = parse_task_assigner(l.assigner())) return *a;
  loc.fail("sim.lifelong.assigner",
           "must be \"first_come\" or \"nearest\", got \"" + l.assigner() + "\"");
}

// sim.lifelong: the goal source on the section's map. Counts against the
// robots (per-robot lines, revealed tasks) are checked once robots is known.
void load_lifelong(RunSetup& s, const FieldLocator& loc) {
  const proto::SimulatorConfig& sim = s.config.sim();
  const proto::LifelongGoals& l = sim.lifelong();
  if (s.robot_runners) {
    if (!s.sim.lifelong_goals)
      loc.fail("tasks.robot_runners",
               "a Robot Runners problem is lifelong: set sim.lifelong_goals: true");
    if (l.source_case() != proto::LifelongGoals::SOURCE_NOT_SET || l.has_reveal())
      loc.fail("sim.lifelong",
               "the Robot Runners problem gives the tasks and numTasksReveal; "
               "only sim.lifelong.assigner applies");
    assigner_of(l, loc);  // checked here, applied once robots is known
    return;               // its queue is built once robots is known
  }
  if (!sim.has_lifelong()) return;
  if (!s.sim.lifelong_goals) loc.fail("sim.lifelong", "needs sim.lifelong_goals: true");
  const auto path_of = [&](const std::string& field, const std::string& file) {
    if (file.empty()) loc.fail(field, "empty path");
    const std::string path = resolve_path(s.config_path, file);
    require_file(loc, field, path);
    return path;
  };
  std::shared_ptr<LifelongTasks> tasks;
  switch (l.source_case()) {
    case proto::LifelongGoals::kFreeCells:
    case proto::LifelongGoals::SOURCE_NOT_SET:
      break;
    case proto::LifelongGoals::kGoalCells: {
      const proto::GoalCells& c = l.goal_cells();
      switch (c.cells_case()) {
        case proto::GoalCells::kShelfFaces:
          if (!c.shelf_faces())
            loc.fail("sim.lifelong.goal_cells.shelf_faces", "only true is meaningful");
          tasks = std::make_shared<LifelongTasks>(
              shelf_face_goals(*s.map, s.map_source + " shelf faces"));
          break;
        case proto::GoalCells::kMarks:
          if (c.marks().empty())
            loc.fail("sim.lifelong.goal_cells.marks", "give the marking characters");
          if (!s.config.map().has_file() && !s.robot_runners)
            loc.fail("sim.lifelong.goal_cells.marks",
                     "needs a map file (map.file) to read the marks from");
          tasks =
              std::make_shared<LifelongTasks>(marked_goal_cells(*s.map, s.map_source, c.marks()));
          break;
        case proto::GoalCells::kFile:
          tasks = std::make_shared<LifelongTasks>(
              read_goal_cell_file(*s.map, path_of("sim.lifelong.goal_cells.file", c.file())));
          break;
        case proto::GoalCells::CELLS_NOT_SET:
          loc.fail("sim.lifelong.goal_cells",
                   "give shelf_faces: true, marks: \"...\" or file: \"...\"");
      }
      break;
    }
    case proto::LifelongGoals::kTaskFile:
      tasks = std::make_shared<LifelongTasks>(
          read_task_file(*s.map, path_of("sim.lifelong.task_file", l.task_file())));
      break;
  }
  const bool queue = tasks && tasks->kind == GoalSourceKind::kQueue;
  if (l.has_assigner() && !queue)
    loc.fail("sim.lifelong.assigner",
             "applies to task queues only (a task file that starts with 'queue')");
  if (l.has_reveal() && !queue)
    loc.fail("sim.lifelong.reveal",
             "applies to task queues only (a task file that starts with 'queue')");
  if (queue) {
    tasks->assigner = assigner_of(l, loc);
    if (l.has_reveal()) tasks->open = checked_uint(loc, "sim.lifelong.reveal", l.reveal());
  }
  s.sim.lifelong_tasks = std::move(tasks);
}

}  // namespace

void load_sim_section(RunSetup& s, const FieldLocator& loc) {
  const proto::SimulatorConfig& sim = s.config.sim();
  if (sim.has_max_steps()) s.sim.max_steps = checked_uint(loc, "sim.max_steps", sim.max_steps());
  if (sim.has_lifelong_goals()) s.sim.lifelong_goals = sim.lifelong_goals();
  if (sim.has_goal_rule()) {
    s.sim_goal_rule_line = loc.line("sim.goal_rule");
    if (sim.goal_rule() == "stay") {
      s.sim.goal_rule = GoalRule::kStay;
    } else if (sim.goal_rule() == "standard") {
      s.sim.goal_rule = GoalRule::kStandard;
    } else {
      loc.fail("sim.goal_rule",
               "must be \"stay\" or \"standard\", got \"" + sim.goal_rule() + "\"");
    }
    if (s.sim.goal_rule == GoalRule::kStandard && s.sim.lifelong_goals)
      loc.fail("sim.goal_rule",
               "\"standard\" is a rule for one-shot episodes; lifelong goals never finish");
  }
  load_reward(sim.reward(), s.sim.reward, loc);
  load_lifelong(s, loc);
}

}  // namespace gp
