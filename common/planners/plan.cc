#include "planners/plan.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "util/json_writer.h"

namespace gp {

void check_planner_task(const GridMap& map, const Task& task, const std::string& planner) {
  const int n = task.num_robots();
  if (static_cast<int>(task.goals.size()) != n)
    throw std::invalid_argument(planner + ": task has different numbers of starts and goals");
  std::vector<uint8_t> start_used(map.num_nodes(), 0), goal_used(map.num_nodes(), 0);
  for (int i = 0; i < n; ++i) {
    const int s = task.starts[i], g = task.goals[i];
    if (s < 0 || s >= map.num_nodes() || g < 0 || g >= map.num_nodes())
      throw std::invalid_argument(planner + ": robot " + std::to_string(i) +
                                  " has a node off the map");
    if (start_used[s] || goal_used[g])
      throw std::invalid_argument(planner + ": robot " + std::to_string(i) +
                                  " shares its start or goal with another robot");
    start_used[s] = goal_used[g] = 1;
  }
}

int Plan::makespan() const {
  int longest = 0;
  for (const auto& p : paths) longest = std::max(longest, static_cast<int>(p.size()) - 1);
  return longest;
}

int64_t Plan::sum_of_costs() const {
  int64_t sum = 0;
  for (const auto& p : paths) sum += p.empty() ? 0 : static_cast<int64_t>(p.size()) - 1;
  return sum;
}

int action_between(const GridMap& map, int from, int to) {
  if (from == to) return kWait;
  for (int a = 1; a < kNumActions; ++a) {
    if (map.next(from, a) == to) return a;
  }
  return -1;
}

namespace {

// JsonWriter writes a non-finite number as null.
constexpr double kNull = std::numeric_limits<double>::quiet_NaN();

void write_cell(JsonWriter& w, const GridMap& map, int node) {
  w.begin_array().value(map.x_of(node)).value(map.y_of(node)).end_array();
}

}  // namespace

std::string plan_json(const GridMap& map, const std::string& map_path, const std::string& method,
                      const Task& task, const Plan& plan, const PlanOutcome& outcome) {
  JsonWriter head(0);
  head.begin_object();
  head.key("format").value("graphprox-plan").key("version").value(2);
  head.key("map").value(map_path);
  head.key("map_size").begin_array().value(map.width()).value(map.height()).end_array();
  if (outcome.embed_grid) {
    head.key("grid").begin_array();
    for (int y = 0; y < map.height(); ++y) {
      std::string row(static_cast<size_t>(map.width()), '.');
      for (int x = 0; x < map.width(); ++x) row[x] = map.is_free(x, y) ? '.' : '@';
      head.value(row);
    }
    head.end_array();
  }
  head.key("method").value(method);
  head.key("seed").value(static_cast<unsigned long long>(outcome.seed));
  head.key("episode").value(outcome.episode);
  head.key("max_steps").value(outcome.max_steps);
  head.key("goal_rule").value(to_string(outcome.goal_rule));
  head.key("steps").value(outcome.steps);
  head.key("finished").value(outcome.arrived == plan.num_robots());
  head.key("planner_solved");
  if (outcome.planner_solved) {
    head.value(*outcome.planner_solved);
  } else {
    head.value(kNull);
  }
  head.key("timed_out").value(outcome.timed_out);
  head.key("metrics").begin_object();
  head.key("robots").value(plan.num_robots()).key("arrived").value(outcome.arrived);
  head.key("makespan").value(outcome.makespan);
  head.key("sum_of_costs").value(static_cast<long long>(outcome.sum_of_costs));
  head.key("moves_of_arrived").value(static_cast<long long>(outcome.moves_of_arrived));
  head.key("vertex_collisions").value(static_cast<long long>(outcome.vertex_collisions));
  head.key("edge_collisions").value(static_cast<long long>(outcome.edge_collisions));
  head.key("illegal_actions").value(static_cast<long long>(outcome.illegal_actions));
  head.key("walled_off").value(outcome.walled_off);
  head.end_object();
  head.key("agents");
  // The writer's text so far ends with the key; the agents follow, one per
  // line, which keeps large plans readable and diffable.
  std::string out = head.str() + " [";
  for (int i = 0; i < plan.num_robots(); ++i) {
    JsonWriter w(0);
    w.begin_object();
    w.key("start");
    write_cell(w, map, task.starts[i]);
    w.key("goal");
    write_cell(w, map, task.goals[i]);
    w.key("arrival");
    const bool known = static_cast<size_t>(i) < outcome.arrival.size() && outcome.arrival[i];
    if (known) {
      w.value(*outcome.arrival[i]);
    } else {
      w.value(kNull);
    }
    w.key("path").begin_array();
    for (const int32_t v : plan.paths[i]) write_cell(w, map, v);
    w.end_array().end_object();
    out += i ? ",\n  " : "\n  ";
    out += w.str();
  }
  out += plan.num_robots() ? "\n]}\n" : "]}\n";
  return out;
}

}  // namespace gp
