#pragma once
// Where lifelong goals come from (issue 21): the goals a robot gets once it
// reaches one, and the files that describe them. The simulator's
// GoalDispatcher (sim/goal_dispatcher.h) hands them out; this is the data,
// as node ids of one map, and its readers.
//
// Sources:
//  * free cells: a uniform draw from the robot's connected component (the
//    default, and the only source before these existed);
//  * goal cells: a uniform draw from a designated set (shelf faces, cells
//    marked on the map, or a cell-list file);
//  * per-robot sequences: robot i visits its listed goals in order, then
//    idles;
//  * a task queue: tasks (each one or more errands, visited in order) are
//    opened in file order, at most `open` at a time, and a robot that is
//    free takes one by the assigner's rule.
//
// Every reader throws InputError naming the file and line.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp {

enum class GoalSourceKind { kFreeCells, kGoalCells, kPerRobot, kQueue };

// How a free robot picks from the open tasks of a queue.
enum class TaskAssigner {
  kFirstCome,  // the task opened first
  kNearest,    // the task whose first errand is fewest steps away (BFS)
};
const char* to_string(TaskAssigner a);
// The assigner named `name` ("first_come", "nearest"); nullopt for any other.
std::optional<TaskAssigner> parse_task_assigner(const std::string& name);

struct LifelongTasks {
  GoalSourceKind kind = GoalSourceKind::kFreeCells;
  std::vector<int32_t> goal_cells;                   // kGoalCells: distinct nodes, at least 2
  std::vector<std::vector<int32_t>> sequences;       // kPerRobot: robot i's goals; kQueue: errands
  TaskAssigner assigner = TaskAssigner::kFirstCome;  // kQueue
  int open = 0;        // kQueue: tasks open at once (the Robot Runners pool); 0 = all
  std::string origin;  // the file or rule the goals came from, for describe()

  // One line for eval headers, e.g. "task queue data/x.tasks (2500 tasks, nearest)".
  std::string describe() const;
};

// Free cells beside an obstacle (NodeType::kPick): shelf faces on a warehouse
// floor. Throws InputError(origin) when there are fewer than 2.
LifelongTasks shelf_face_goals(const GridMap& map, const std::string& origin);

// The free cells of a MovingAI-format map file whose character is one of
// `marks` (for example "E" or "S" on a Robot Runners map). The map's rows are
// read again from `map_path`, which must be the file `map` was read from.
LifelongTasks marked_goal_cells(const GridMap& map, const std::string& map_path,
                                const std::string& marks);

// A cell-list file: "x y" per line, '#' comments and blank lines allowed;
// every cell free, none listed twice, at least 2.
LifelongTasks read_goal_cell_file(const GridMap& map, const std::string& path);

// A GraphProx task file. The first line that is not a comment is "queue" or
// "per_robot"; every following line is one task (queue) or one robot's goal
// sequence (per_robot, line k for robot k): its cells as "x,y" separated by
// spaces, in the order they are visited.
LifelongTasks read_task_file(const GridMap& map, const std::string& path);

// A League of Robot Runners problem (github.com/MAPF-Competition/Start-Kit,
// Input_Output_Format.md): the JSON names the map, agents and tasks files
// (relative to itself), teamSize and numTasksReveal. Locations are
// row * width + column; a task is a comma-separated list of errands.
struct RobotRunnersProblem {
  std::string map_path;         // resolved
  std::vector<int32_t> starts;  // cell indices (row * width + column) of the first teamSize agents
  std::vector<std::vector<int32_t>> tasks;  // errand cell indices
  int team_size = 0;
  double tasks_reveal = 1.0;
  std::string agents_path, tasks_path;
  std::vector<int> start_lines, task_lines;  // where each start and task is, for errors
};

// The JSON and its agents and tasks files (syntax and counts).
RobotRunnersProblem read_robot_runners_problem(const std::string& json_path);

// Node ids on `map` (which must be the problem's map): starts for the task
// source, and the tasks as a queue with ceil(tasks_reveal * robots) open.
// Throws InputError naming the agents or tasks file line of a location off
// the map or on an obstacle, or two agents sharing a start.
std::vector<int32_t> robot_runners_starts(const RobotRunnersProblem& p, const GridMap& map,
                                          int robots);
LifelongTasks robot_runners_queue(const RobotRunnersProblem& p, const GridMap& map, int robots,
                                  TaskAssigner assigner);

}  // namespace gp
