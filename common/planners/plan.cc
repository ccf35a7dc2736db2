#include "planners/plan.h"

#include <algorithm>

#include "util/json_writer.h"

namespace gp {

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

void write_cell(JsonWriter& w, const GridMap& map, int node) {
  w.begin_array().value(map.x_of(node)).value(map.y_of(node)).end_array();
}

}  // namespace

std::string plan_json(const GridMap& map, const std::string& map_path, const std::string& method,
                      const Task& task, const Plan& plan) {
  // One agent per line keeps large plans readable and diffable; each agent
  // object is written compactly by JsonWriter.
  std::string out = "{\"map\": \"" + json_escape(map_path) + "\", \"method\": \"" +
                    json_escape(method) + "\", \"agents\": [";
  for (int i = 0; i < plan.num_robots(); ++i) {
    JsonWriter w(0);
    w.begin_object();
    w.key("start");
    write_cell(w, map, task.starts[i]);
    w.key("goal");
    write_cell(w, map, task.goals[i]);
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
