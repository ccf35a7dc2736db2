#include "warehouse/lifelong_tasks.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <unordered_map>

#include "util/input_error.h"
#include "util/json_reader.h"
#include "warehouse/movingai.h"
#include "warehouse/text_input.h"

namespace gp {
namespace {

std::string cell_name(int x, int y) {
  return "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
}

// The node of cell (x, y), or InputError(file, line) naming why there is none.
int32_t free_node(const GridMap& map, int x, int y, const std::string& file, int line) {
  if (!map.in_bounds(x, y)) {
    throw InputError(file, line,
                     "cell " + cell_name(x, y) + " is off the " + std::to_string(map.width()) +
                         "x" + std::to_string(map.height()) + " map " + map.name());
  }
  const int v = map.node_at(x, y);
  if (v < 0) throw InputError(file, line, "cell " + cell_name(x, y) + " is an obstacle");
  return v;
}

// "x,y" -> node.
int32_t parse_cell(const GridMap& map, const std::string& word, const std::string& file, int line) {
  const size_t comma = word.find(',');
  int x = 0, y = 0;
  if (comma == std::string::npos || !parse_int(word.substr(0, comma), x) ||
      !parse_int(word.substr(comma + 1), y)) {
    throw InputError(file, line, "expected a cell as x,y, got '" + word + "'");
  }
  return free_node(map, x, y, file, line);
}

LifelongTasks goal_cells_checked(std::vector<int32_t> cells, const std::string& origin) {
  if (cells.size() < 2) {
    throw InputError(origin, 0,
                     "needs at least 2 goal cells, found " + std::to_string(cells.size()));
  }
  LifelongTasks t;
  t.kind = GoalSourceKind::kGoalCells;
  t.goal_cells = std::move(cells);
  t.origin = origin;
  return t;
}

std::string resolve_beside(const std::string& file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(file).parent_path() / p).string();
}

// A Robot Runners count line followed by that many data lines, '#' lines
// skipped (the 2026 files open with "# version for LoRR 2026").
std::vector<std::pair<int, std::string>> counted_lines(const std::string& path, const char* what,
                                                       int& count) {
  auto in = open_for_reading(path);
  std::string line;
  int line_no = 0;
  count = -1;
  std::vector<std::pair<int, std::string>> rows;
  while (read_line(in, line, line_no)) {
    if (is_blank_or_comment(line)) continue;
    if (count < 0) {
      if (!parse_int(line, count) || count < 0)
        throw InputError(path, line_no,
                         std::string("expected the number of ") + what + ", got '" + line + "'");
      continue;
    }
    rows.emplace_back(line_no, line);
  }
  if (count < 0) throw InputError(path, line_no, std::string("empty: no number of ") + what);
  if (static_cast<int>(rows.size()) != count) {
    throw InputError(path, line_no,
                     "the first line says " + std::to_string(count) + " " + what + ", found " +
                         std::to_string(rows.size()));
  }
  return rows;
}

// A location's syntax; whether it is on the map is checked once the map is read.
int parse_location(const std::string& s, const std::string& path, int line) {
  int v = 0;
  if (!parse_int(s, v) || v < 0)
    throw InputError(path, line, "expected a location (row * width + column), got '" + s + "'");
  return v;
}

}  // namespace

const char* to_string(TaskAssigner a) {
  return a == TaskAssigner::kNearest ? "nearest" : "first_come";
}

std::optional<TaskAssigner> parse_task_assigner(const std::string& name) {
  for (TaskAssigner a : {TaskAssigner::kFirstCome, TaskAssigner::kNearest})
    if (name == to_string(a)) return a;
  return std::nullopt;
}

std::string LifelongTasks::describe() const {
  switch (kind) {
    case GoalSourceKind::kFreeCells:
      return "uniform free cells";
    case GoalSourceKind::kGoalCells:
      return std::to_string(goal_cells.size()) + " goal cells (" + origin + ")";
    case GoalSourceKind::kPerRobot:
      return "per-robot goal sequences " + origin;
    case GoalSourceKind::kQueue:
      return "task queue " + origin + " (" + std::to_string(sequences.size()) + " tasks, " +
             (open > 0 ? std::to_string(open) + " revealed" : std::string("all revealed")) + ", " +
             to_string(assigner) + ")";
  }
  return {};
}

LifelongTasks shelf_face_goals(const GridMap& map, const std::string& origin) {
  std::vector<int32_t> cells;
  for (int v = 0; v < map.num_nodes(); ++v)
    if (map.node_type(v) == NodeType::kPick) cells.push_back(v);
  return goal_cells_checked(std::move(cells), origin);
}

LifelongTasks marked_goal_cells(const GridMap& map, const std::string& map_path,
                                const std::string& marks) {
  std::string chars;
  const GridMap again = read_movingai_map(map_path, &chars);
  if (again.width() != map.width() || again.height() != map.height())
    throw InputError(map_path, 0, "is not the map the goal cells are for (" + map.name() + ")");
  std::vector<int32_t> cells;
  for (int v = 0; v < map.num_nodes(); ++v)
    if (marks.find(chars[static_cast<size_t>(map.cell_of(v))]) != std::string::npos)
      cells.push_back(v);
  return goal_cells_checked(std::move(cells), map_path + " cells marked '" + marks + "'");
}

LifelongTasks read_goal_cell_file(const GridMap& map, const std::string& path) {
  auto in = open_for_reading(path);
  std::string line;
  int line_no = 0;
  std::vector<int32_t> cells;
  std::unordered_map<int32_t, int> listed;  // node -> line
  while (read_line(in, line, line_no)) {
    if (is_blank_or_comment(line)) continue;
    std::istringstream fields(line);
    std::string xs, ys, extra;
    int x = 0, y = 0;
    fields >> xs >> ys;
    if (!parse_int(xs, x) || !parse_int(ys, y) || (fields >> extra))
      throw InputError(path, line_no, "expected 'x y', got '" + line + "'");
    const int32_t v = free_node(map, x, y, path, line_no);
    const auto [it, fresh] = listed.emplace(v, line_no);
    if (!fresh) {
      throw InputError(path, line_no,
                       "cell " + cell_name(x, y) + " is listed twice (first on line " +
                           std::to_string(it->second) + ")");
    }
    cells.push_back(v);
  }
  return goal_cells_checked(std::move(cells), path);
}

LifelongTasks read_task_file(const GridMap& map, const std::string& path) {
  auto in = open_for_reading(path);
  std::string line;
  int line_no = 0;
  LifelongTasks t;
  t.origin = path;
  bool have_kind = false;
  while (read_line(in, line, line_no)) {
    if (is_blank_or_comment(line)) continue;
    std::istringstream fields(line);
    std::string word;
    if (!have_kind) {
      fields >> word;
      if (word == "queue") {
        t.kind = GoalSourceKind::kQueue;
      } else if (word == "per_robot") {
        t.kind = GoalSourceKind::kPerRobot;
      } else {
        throw InputError(path, line_no,
                         "the first line must be 'queue' or 'per_robot', got '" + line + "'");
      }
      if (fields >> word)
        throw InputError(path, line_no, "unexpected '" + word + "' after the kind");
      have_kind = true;
      continue;
    }
    std::vector<int32_t> errands;
    while (fields >> word) errands.push_back(parse_cell(map, word, path, line_no));
    t.sequences.push_back(std::move(errands));
  }
  if (!have_kind) throw InputError(path, line_no, "empty: expected 'queue' or 'per_robot'");
  if (t.sequences.empty()) throw InputError(path, line_no, "lists no tasks");
  return t;
}

RobotRunnersProblem read_robot_runners_problem(const std::string& json_path) {
  const Json j = read_json_file(json_path);
  const auto field = [&](const char* key, Json::Type type) -> const Json& {
    if (!j.has(key)) throw InputError(json_path, 0, std::string("missing \"") + key + "\"");
    const Json& v = j[key];
    if (v.type != type)
      throw InputError(json_path, 0, std::string("\"") + key + "\" has the wrong type");
    return v;
  };
  RobotRunnersProblem p;
  p.map_path = resolve_beside(json_path, field("mapFile", Json::Type::kString).string);
  p.agents_path = resolve_beside(json_path, field("agentFile", Json::Type::kString).string);
  p.tasks_path = resolve_beside(json_path, field("taskFile", Json::Type::kString).string);
  const double team = field("teamSize", Json::Type::kNumber).number;
  if (!(team >= 1 && team <= 1e7 && team == std::floor(team)))
    throw InputError(json_path, 0,
                     "\"teamSize\" must be a whole number >= 1, got " + std::to_string(team));
  p.team_size = static_cast<int>(team);
  if (j.has("numTasksReveal")) {
    p.tasks_reveal = field("numTasksReveal", Json::Type::kNumber).number;
    if (!(p.tasks_reveal >= 1.0 && p.tasks_reveal <= 1000.0))
      throw InputError(
          json_path, 0,
          "\"numTasksReveal\" must be in [1, 1000], got " + std::to_string(p.tasks_reveal));
  }
  int agents = 0;
  const auto agent_rows = counted_lines(p.agents_path, "agents", agents);
  if (agents < p.team_size) {
    throw InputError(p.agents_path, 0,
                     "has " + std::to_string(agents) + " agents, " + json_path + " says teamSize " +
                         std::to_string(p.team_size));
  }
  for (int i = 0; i < p.team_size; ++i) {
    const auto& [line, text] = agent_rows[static_cast<size_t>(i)];
    p.start_lines.push_back(line);
    p.starts.push_back(parse_location(text, p.agents_path, line));
  }
  int tasks = 0;
  const auto task_rows = counted_lines(p.tasks_path, "tasks", tasks);
  if (tasks == 0) throw InputError(p.tasks_path, 0, "lists no tasks");
  for (const auto& [line, text] : task_rows) {
    p.task_lines.push_back(line);
    std::vector<int32_t> errands;
    std::stringstream fields(text);
    std::string item;
    while (std::getline(fields, item, ','))
      errands.push_back(parse_location(item, p.tasks_path, line));
    if (errands.empty()) throw InputError(p.tasks_path, line, "a task with no errands");
    p.tasks.push_back(std::move(errands));
  }
  return p;
}

namespace {

// Cell index -> node, with the file line it came from in errors.
int32_t location_node(const GridMap& map, int cell, const std::string& path, int line) {
  if (cell >= map.num_cells()) {
    throw InputError(path, line,
                     "location " + std::to_string(cell) + " is off the " +
                         std::to_string(map.width()) + "x" + std::to_string(map.height()) +
                         " map (at most " + std::to_string(map.num_cells() - 1) + ")");
  }
  return free_node(map, cell % map.width(), cell / map.width(), path, line);
}

}  // namespace

std::vector<int32_t> robot_runners_starts(const RobotRunnersProblem& p, const GridMap& map,
                                          int robots) {
  if (robots > p.team_size) {
    throw InputError(p.agents_path, 0,
                     std::to_string(robots) + " robots asked for, the problem's teamSize is " +
                         std::to_string(p.team_size));
  }
  std::vector<int32_t> starts;
  std::unordered_map<int32_t, int> used;  // node -> agent
  for (int i = 0; i < robots; ++i) {
    const int line = p.start_lines[static_cast<size_t>(i)];
    const int32_t v = location_node(map, p.starts[static_cast<size_t>(i)], p.agents_path, line);
    const auto [it, fresh] = used.emplace(v, i);
    if (!fresh) {
      throw InputError(p.agents_path, line,
                       "agent " + std::to_string(i) + " starts where agent " +
                           std::to_string(it->second) + " does");
    }
    starts.push_back(v);
  }
  return starts;
}

LifelongTasks robot_runners_queue(const RobotRunnersProblem& p, const GridMap& map, int robots,
                                  TaskAssigner assigner) {
  LifelongTasks t;
  t.kind = GoalSourceKind::kQueue;
  t.assigner = assigner;
  t.origin = p.tasks_path;
  t.open = static_cast<int>(std::ceil(p.tasks_reveal * robots));
  t.sequences.reserve(p.tasks.size());
  for (size_t k = 0; k < p.tasks.size(); ++k) {
    std::vector<int32_t> errands;
    for (const int cell : p.tasks[k])
      errands.push_back(location_node(map, cell, p.tasks_path, p.task_lines[k]));
    t.sequences.push_back(std::move(errands));
  }
  return t;
}

}  // namespace gp
