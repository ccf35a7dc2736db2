// graphprox bench planners: CBS success rate and solve times on 40x40
// warehouses, PIBT milliseconds per step at scale, LaCAM solve times on the
// MovingAI warehouse under both goal rules. Prints, asserts nothing.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "bench/bench_config.h"
#include "bench/bench_planners.h"
#include "bench/json_output.h"
#include "config/run_config.h"
#include "eval/evaluation.h"
#include "eval/pibt_controller.h"
#include "planners/cbs.h"
#include "planners/lacam.h"
#include "planners/plan_validator.h"
#include "util/json_writer.h"
#include "util/stats.h"
#include "warehouse/bfs.h"
#include "warehouse/movingai.h"
#include "warehouse/warehouse_generator.h"

namespace gp::bench {
namespace {

struct CbsRow {
  int robots = 0;
  int instances = 0;
  int solved = 0;
  int invalid = 0;
  std::vector<double> solved_s;  // solve times of the solved instances
  std::vector<double> nodes;     // high-level nodes expanded, solved instances
};

struct PibtRow {
  int robots = 0;
  MethodSummary summary;
};

struct LacamRow {
  int robots = 0;
  GoalRule rule = GoalRule::kStay;
  int instances = 0, solved = 0, invalid = 0;
  std::vector<double> solved_s;
  std::vector<double> soc_ratio;  // sum of costs / sum of shortest-path distances
};

// LaCAM on warehouse-10-20-10-2-1 with the first `robots` rows of
// random-k.scen, k = 1..instances (at most 5: the scenario files shipped).
std::vector<LacamRow> bench_lacam(const BenchPlannersArgs& a) {
  const std::string dir = std::string(GRAPHPROX_SOURCE_DIR) + "/data/mapf-benchmark/";
  const auto map =
      std::make_shared<const GridMap>(read_movingai_map(dir + "warehouse-10-20-10-2-1.map"));
  const int files = std::min(a.instances, 5);
  std::printf("LaCAM on %s, random-1..%d.scen, %.0f s limit each\n", map->name().c_str(), files,
              a.time_limit_s);
  std::vector<LacamRow> rows;
  for (const std::string& rule_name : a.lacam_rules) {
    const GoalRule rule = rule_name == "stay" ? GoalRule::kStay : GoalRule::kStandard;
    for (int robots : a.lacam_robots) {
      LacamRow row;
      row.robots = robots;
      row.rule = rule;
      for (int k = 1; k <= files; ++k) {
        const Scenario scen = read_movingai_scen(dir + "warehouse-10-20-10-2-1-random-" +
                                                 std::to_string(k) + ".scen");
        Task task;
        for (int i = 0; i < robots && i < static_cast<int>(scen.entries.size()); ++i) {
          const ScenarioEntry& e = scen.entries[static_cast<size_t>(i)];
          task.starts.push_back(map->node_at(e.start_x, e.start_y));
          task.goals.push_back(map->node_at(e.goal_x, e.goal_y));
        }
        PlannerLimits limits;
        limits.time_limit_s = a.time_limit_s;
        limits.max_steps = 5000;
        limits.goal_rule = rule;
        const PlanResult r = LacamPlanner(a.seed).solve(map, task, limits);
        ++row.instances;
        if (r.solved) {
          if (!validate_plan(*map, task, r.plan, true, rule).ok) {
            ++row.invalid;
            continue;
          }
          ++row.solved;
          row.solved_s.push_back(r.solve_s);
          row.soc_ratio.push_back(static_cast<double>(r.plan.sum_of_costs()) /
                                  static_cast<double>(sum_of_shortest_paths(*map, task)));
        }
        std::fprintf(stderr, "  lacam (%s rule) %4d robots, random-%d: %s in %.2f s (%s)\n",
                     to_string(rule), robots, k, r.solved ? "solved" : "failed", r.solve_s,
                     r.message.c_str());
      }
      std::printf(
          "  %s rule, %4d robots: solved %d/%d, median solve %.3f s, sum of costs %.3fx the "
          "shortest paths%s\n",
          to_string(rule), robots, row.solved, row.instances, median(row.solved_s),
          median(row.soc_ratio), row.invalid ? " (INVALID PLANS)" : "");
      std::fflush(stdout);
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace

int run_bench_planners(const BenchPlannersArgs& a) {
  auto map = std::make_shared<const GridMap>(generate_warehouse(WarehouseSpec{}));
  std::vector<CbsRow> rows;
  PlannerLimits limits;
  limits.time_limit_s = a.time_limit_s;
  std::printf("CBS on %s, %d instances per size, %.0f s limit each\n", map->name().c_str(),
              a.instances, a.time_limit_s);
  for (int robots : a.cbs_robots) {
    CbsRow row;
    row.robots = robots;
    RandomTaskSource tasks(map, robots, a.seed);
    Task task;
    for (int k = 0; k < a.instances; ++k) {
      tasks.make(static_cast<uint64_t>(k), task);
      const PlanResult r = CbsPlanner().solve(map, task, limits);
      ++row.instances;
      if (r.solved) {
        if (!validate_plan(*map, task, r.plan).ok) {
          ++row.invalid;
          continue;
        }
        ++row.solved;
        row.solved_s.push_back(r.solve_s);
        row.nodes.push_back(static_cast<double>(r.nodes_expanded));
      }
      std::fprintf(stderr, "  cbs %3d robots, instance %d: %s in %.2f s (%s)\n", robots, k,
                   r.solved ? "solved" : "failed", r.solve_s, r.message.c_str());
    }
    std::printf("  %3d robots: solved %d/%d, median solve %.3f s, median nodes %.0f%s\n", robots,
                row.solved, row.instances, median(row.solved_s), median(row.nodes),
                row.invalid ? " (INVALID PLANS)" : "");
    std::fflush(stdout);
    rows.push_back(row);
  }
  // PIBT online on a large floor (1000 robots do not fit a 40x40 one).
  WarehouseSpec large_spec;
  large_spec.width = 160;
  large_spec.height = 60;
  RunSetup large;
  large.map = std::make_shared<const GridMap>(generate_warehouse(large_spec));
  large.map_source = large.map->name();
  large.sim.max_steps = 1000;
  std::vector<PibtRow> pibt_rows;
  std::printf("PIBT online on %s (%d free cells), %d episodes each, %d-step limit\n",
              large.map_source.c_str(), large.map->num_nodes(), a.instances, large.sim.max_steps);
  for (int robots : a.pibt_robots) {
    large.robots = robots;
    PibtController pibt;
    EvalOptions options;
    options.episodes = a.instances;
    options.seed = a.seed;
    PibtRow row{robots, evaluate(large, pibt, options)};
    std::printf(
        "  %4d robots: %.3f ms per step (± %.3f), success %.1f%%, all arrived in %.0f%% of "
        "episodes, collisions %.1f\n",
        robots, row.summary.decision_ms.mean, row.summary.decision_ms.std,
        row.summary.success_rate.mean, row.summary.all_success_rate.mean,
        row.summary.collisions.mean);
    std::fflush(stdout);
    pibt_rows.push_back(std::move(row));
  }
  const std::vector<LacamRow> lacam_rows = bench_lacam(a);
  if (!a.json_path.empty()) {
    JsonWriter w;
    w.begin_object().key("map").value(map->name()).key("time_limit_s").value(a.time_limit_s);
    w.key("cbs").begin_array();
    for (const CbsRow& r : rows) {
      w.begin_object().key("robots").value(r.robots).key("instances").value(r.instances);
      w.key("solved").value(r.solved).key("invalid").value(r.invalid);
      w.key("median_solve_s").value(median(r.solved_s)).key("median_nodes").value(median(r.nodes));
      w.end_object();
    }
    w.end_array();
    w.key("pibt").begin_array();
    for (const PibtRow& r : pibt_rows) {
      w.begin_object().key("robots").value(r.robots).key("map").value(large.map_source);
      w.key("ms_per_step").value(r.summary.decision_ms.mean);
      w.key("success_rate").value(r.summary.success_rate.mean);
      w.key("all_success_rate").value(r.summary.all_success_rate.mean);
      w.end_object();
    }
    w.end_array();
    w.key("lacam").begin_array();
    for (const LacamRow& r : lacam_rows) {
      w.begin_object().key("robots").value(r.robots).key("goal_rule").value(to_string(r.rule));
      w.key("instances").value(r.instances).key("solved").value(r.solved);
      w.key("invalid").value(r.invalid).key("median_solve_s").value(median(r.solved_s));
      w.key("median_soc_over_shortest").value(median(r.soc_ratio));
      w.end_object();
    }
    w.end_array().end_object();
    write_json_output(a.json_path, w.str());
  }
  return 0;
}

}  // namespace gp::bench
