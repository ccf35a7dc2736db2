// graphprox bench planners: CBS success rate and solve times on 40x40
// warehouses, PIBT milliseconds per step at scale. Prints, asserts nothing.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli/bench_planners.h"
#include "planners/cbs.h"
#include "planners/pibt.h"
#include "planners/plan_validator.h"
#include "util/json_writer.h"
#include "warehouse/warehouse_generator.h"

namespace gp::cli {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct CbsRow {
  int robots = 0;
  int instances = 0;
  int solved = 0;
  int invalid = 0;
  std::vector<double> solved_s;  // solve times of the solved instances
  std::vector<double> nodes;     // high-level nodes expanded, solved instances
};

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
    w.end_array().end_object();
    std::FILE* f = std::fopen(a.json_path.c_str(), "w");
    if (f) {
      std::fputs((w.str() + "\n").c_str(), f);
      std::fclose(f);
    }
  }
  return 0;
}

}  // namespace gp::cli
