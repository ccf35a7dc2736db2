#include "eval/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "util/clock.h"
#include "util/json_writer.h"
#include "util/machine.h"
#include "util/rng.h"
#include "warehouse/bfs.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;

std::string pm(const MeanStd& v, int decimals) {
  if (std::isnan(v.mean)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f ± %.*f", decimals, v.mean, decimals, v.std);
  return buf;
}

void write_mean_std(JsonWriter& w, const std::string& key, const MeanStd& v) {
  w.key(key).begin_object().key("mean").value(v.mean).key("std").value(v.std).end_object();
}

}  // namespace

uint64_t method_seed(uint64_t seed, uint64_t episode) {
  return derive_seed(seed ^ 0x5bd1e995ULL, episode);
}

RecordedEpisode record_episode(WarehouseSim& sim, Controller& controller, const Task& task,
                               uint64_t episode, uint64_t seed) {
  RecordedEpisode r;
  std::vector<uint8_t> actions(sim.num_robots());
  sim.reset(task, episode);
  r.trace.start(sim);
  const auto begin = Clock::now();
  controller.begin_episode(sim, seed);
  while (!sim.over()) {
    controller.act(sim, actions.data());
    sim.step(actions.data());
    r.trace.record(sim);
  }
  r.solve_s = seconds_since(begin);
  r.timed_out = controller.timed_out();
  return r;
}

MethodSummary evaluate(const RunSetup& setup, Controller& controller, const EvalOptions& options) {
  auto tasks = setup.make_tasks(options.seed);
  WarehouseSim sim(setup.map, setup.sim, setup.robots, options.seed);
  std::vector<uint8_t> actions(setup.robots);
  Task task;
  std::vector<EpisodeResult> results;
  results.reserve(options.episodes);
  for (int e = 0; e < options.episodes; ++e) {
    tasks->make(static_cast<uint64_t>(e), task);
    sim.reset(task, static_cast<uint64_t>(e));
    EpisodeResult r;
    r.lifelong = setup.sim.lifelong_goals;
    if (!setup.sim.lifelong_goals) r.shortest_sum = sum_of_shortest_paths(*setup.map, task);
    const auto begin = Clock::now();
    controller.begin_episode(sim, method_seed(options.seed, static_cast<uint64_t>(e)));
    double solve = seconds_since(begin);
    double acting = 0.0;
    int steps = 0;
    while (!sim.over()) {
      const auto t0 = Clock::now();
      controller.act(sim, actions.data());
      acting += seconds_since(t0);
      sim.step(actions.data());
      ++steps;
    }
    r.metrics = sim.metrics();
    r.solve_s = solve + acting;
    r.decision_ms = steps ? 1000.0 * acting / steps : 0.0;
    r.timed_out = controller.timed_out();
    results.push_back(r);
    if (options.on_episode) options.on_episode(e, r);
  }
  return summarise(controller.name(), std::move(results));
}

namespace {

double service_time_p95(const EpisodeMetrics& m) {
  return percentile(std::vector<double>(m.service_times.begin(), m.service_times.end()), 95);
}

MeanStd mean_std_or_nan(const std::vector<double>& v) {
  return v.empty() ? MeanStd{std::nan(""), std::nan("")} : mean_std(v);
}

}  // namespace

std::string lifelong_goal_source(const SimConfig& sim) {
  return sim.lifelong_tasks ? sim.lifelong_tasks->describe() : LifelongTasks{}.describe();
}

std::string lifelong_summary(const EpisodeMetrics& m) {
  double sum = 0;
  for (const int32_t t : m.service_times) sum += t;
  const double mean = m.service_times.empty() ? std::nan("") : sum / m.service_times.size();
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%lld goals reached, %.3f goals/step, service mean %.1f steps (p95 %.0f)",
                static_cast<long long>(m.goals_reached), m.throughput(), mean, service_time_p95(m));
  return buf;
}

MethodSummary summarise(const std::string& method, std::vector<EpisodeResult> episodes) {
  MethodSummary s;
  s.method = method;
  s.episodes = static_cast<int>(episodes.size());
  std::vector<double> success, all, makespan, soc, coll, walled, path, dec, solve, ratio;
  std::vector<double> throughput, service_mean, service_p95, coll_rate, tasks_rate;
  for (const EpisodeResult& r : episodes) {
    const EpisodeMetrics& m = r.metrics;
    success.push_back(m.success_rate());
    all.push_back(m.all_arrived() ? 100.0 : 0.0);
    makespan.push_back(m.makespan);
    soc.push_back(static_cast<double>(m.sum_of_costs));
    coll.push_back(static_cast<double>(m.collisions()));
    walled.push_back(m.walled_off);
    if (m.arrived > 0) path.push_back(m.avg_path_length());
    if (m.all_arrived() && r.shortest_sum > 0)
      ratio.push_back(static_cast<double>(m.sum_of_costs) / static_cast<double>(r.shortest_sum));
    if (r.lifelong) {
      s.lifelong = true;
      throughput.push_back(m.throughput());
      tasks_rate.push_back(m.steps ? static_cast<double>(m.tasks_finished) / m.steps
                                   : std::nan(""));
      coll_rate.push_back(m.collisions_per_robot_step());
      if (!m.service_times.empty()) {
        double sum = 0;
        for (const int32_t t : m.service_times) sum += t;
        service_mean.push_back(sum / static_cast<double>(m.service_times.size()));
        service_p95.push_back(service_time_p95(m));
      }
    }
    dec.push_back(r.decision_ms);
    solve.push_back(r.solve_s);
    s.timeouts += r.timed_out ? 1 : 0;
  }
  s.success_rate = mean_std(success);
  s.all_success_rate = mean_std(all);
  s.makespan = mean_std(makespan);
  s.sum_of_costs = mean_std(soc);
  s.collisions = mean_std(coll);
  s.walled_off = mean_std(walled);
  s.avg_path_length = path.empty() ? MeanStd{std::nan(""), std::nan("")} : mean_std(path);
  s.soc_over_shortest = mean_std_or_nan(ratio);
  s.throughput = mean_std_or_nan(throughput);
  s.tasks_per_step = mean_std_or_nan(tasks_rate);
  s.service_mean = mean_std_or_nan(service_mean);
  s.service_p95 = mean_std_or_nan(service_p95);
  s.collisions_per_robot_step = mean_std_or_nan(coll_rate);
  s.decision_ms = mean_std(dec);
  s.solve_s = mean_std(solve);
  s.per_episode = std::move(episodes);
  return s;
}

std::string format_table(const std::vector<MethodSummary>& summaries) {
  struct Column {
    const char* title;
    std::string (*cell)(const MethodSummary&);
  };
  static const Column kColumns[] = {
      {"method", [](const MethodSummary& s) { return s.method; }},
      {"success %", [](const MethodSummary& s) { return pm(s.success_rate, 1); }},
      {"all-success %", [](const MethodSummary& s) { return pm(s.all_success_rate, 1); }},
      {"makespan", [](const MethodSummary& s) { return pm(s.makespan, 1); }},
      {"sum of costs", [](const MethodSummary& s) { return pm(s.sum_of_costs, 0); }},
      {"SoC / shortest", [](const MethodSummary& s) { return pm(s.soc_over_shortest, 3); }},
      {"collisions", [](const MethodSummary& s) { return pm(s.collisions, 1); }},
      {"avg path", [](const MethodSummary& s) { return pm(s.avg_path_length, 1); }},
      {"decision ms", [](const MethodSummary& s) { return pm(s.decision_ms, 4); }},
      {"solve s", [](const MethodSummary& s) { return pm(s.solve_s, 3); }},
      {"timeouts",
       [](const MethodSummary& s) {
         return std::to_string(s.timeouts) + "/" + std::to_string(s.episodes);
       }},
  };
  // Lifelong runs: the figures that mean something when goals keep coming.
  static const Column kLifelongColumns[] = {
      {"method", [](const MethodSummary& s) { return s.method; }},
      {"goals / step", [](const MethodSummary& s) { return pm(s.throughput, 3); }},
      {"tasks / step", [](const MethodSummary& s) { return pm(s.tasks_per_step, 3); }},
      {"service mean", [](const MethodSummary& s) { return pm(s.service_mean, 1); }},
      {"service p95", [](const MethodSummary& s) { return pm(s.service_p95, 1); }},
      {"collisions / robot-step",
       [](const MethodSummary& s) { return pm(s.collisions_per_robot_step, 4); }},
      {"decision ms", [](const MethodSummary& s) { return pm(s.decision_ms, 4); }},
      {"solve s", [](const MethodSummary& s) { return pm(s.solve_s, 3); }},
  };
  const bool lifelong = !summaries.empty() && summaries.front().lifelong;
  std::vector<Column> columns(std::begin(kColumns), std::end(kColumns));
  if (lifelong) columns.assign(std::begin(kLifelongColumns), std::end(kLifelongColumns));
  std::vector<std::vector<std::string>> rows;
  std::vector<size_t> width;
  // Width in characters, counting the two-byte '±' once.
  const auto display_width = [](const std::string& c) {
    size_t w = 0;
    for (unsigned char ch : c) w += (ch & 0xC0) != 0x80;
    return w;
  };
  rows.emplace_back();
  for (const Column& col : columns) rows.back().push_back(col.title);
  for (const MethodSummary& s : summaries) {
    rows.emplace_back();
    for (const Column& col : columns) rows.back().push_back(col.cell(s));
  }
  width.assign(rows.front().size(), 0);
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], display_width(row[i]));
  }
  std::string out;
  for (size_t r = 0; r < rows.size(); ++r) {
    out += "|";
    for (size_t i = 0; i < rows[r].size(); ++i) {
      out += " " + rows[r][i] + std::string(width[i] - display_width(rows[r][i]), ' ') + " |";
    }
    out += "\n";
    if (r == 0) {
      out += "|";
      for (size_t w : width) out += std::string(w + 2, '-') + "|";
      out += "\n";
    }
  }
  return out;
}

std::string eval_json(const RunSetup& setup, const EvalOptions& options,
                      const std::vector<MethodSummary>& summaries) {
  JsonWriter w;
  w.begin_object();
  w.key("tasks").begin_object();
  w.key("map").value(setup.map_source);
  w.key("map_size").begin_array().value(setup.map->width()).value(setup.map->height()).end_array();
  w.key("free_cells").value(setup.map->num_nodes());
  w.key("source").value(setup.robot_runners ? "robot_runners"
                        : setup.scenario    ? "scenario"
                                            : "random");
  if (setup.robot_runners)
    w.key("robot_runners_problem").value(setup.config.tasks().robot_runners().problem());
  if (setup.scenario) w.key("scenario").value(setup.scenario->path);
  if (!setup.config_path.empty()) w.key("config").value(setup.config_path);
  w.key("robots").value(setup.robots);
  w.key("episodes").value(options.episodes);
  w.key("seed").value(static_cast<unsigned long long>(options.seed));
  w.key("max_steps").value(setup.sim.max_steps);
  w.key("lifelong_goals").value(setup.sim.lifelong_goals);
  if (setup.sim.lifelong_goals) w.key("goal_source").value(lifelong_goal_source(setup.sim));
  w.key("goal_rule").value(to_string(setup.sim.goal_rule));
  w.key("planner_time_limit_s").value(setup.planner_limits.time_limit_s);
  w.end_object();
  w.key("machine").value(machine_description());
  w.key("generated_utc").value(utc_timestamp());
  w.key("methods").begin_object();
  for (const MethodSummary& s : summaries) {
    w.key(s.method).begin_object();
    if (!s.policy.empty()) w.key("policy").value(s.policy);
    w.key("episodes").value(s.episodes);
    write_mean_std(w, "success_rate", s.success_rate);
    write_mean_std(w, "all_success_rate", s.all_success_rate);
    write_mean_std(w, "makespan", s.makespan);
    write_mean_std(w, "sum_of_costs", s.sum_of_costs);
    write_mean_std(w, "soc_over_shortest", s.soc_over_shortest);
    if (s.lifelong) {
      write_mean_std(w, "throughput", s.throughput);
      write_mean_std(w, "tasks_per_step", s.tasks_per_step);
      write_mean_std(w, "service_time_mean", s.service_mean);
      write_mean_std(w, "service_time_p95", s.service_p95);
      write_mean_std(w, "collisions_per_robot_step", s.collisions_per_robot_step);
    }
    write_mean_std(w, "collisions", s.collisions);
    if (!s.lifelong) write_mean_std(w, "walled_off", s.walled_off);
    write_mean_std(w, "avg_path_length", s.avg_path_length);
    write_mean_std(w, "decision_ms", s.decision_ms);
    write_mean_std(w, "solve_s", s.solve_s);
    w.key("timeouts").value(s.timeouts);
    w.end_object();
  }
  w.end_object();
  w.end_object();
  return w.str() + "\n";
}

}  // namespace gp
