#include "bench/bench_lifelong.h"

#include <cstdio>

#include "bench/json_output.h"
#include "config/run_config.h"
#include "eval/evaluation.h"
#include "eval/pibt_controller.h"
#include "model/torch_runtime.h"
#include "policy/learned_controller.h"
#include "util/input_error.h"
#include "util/json_writer.h"
#include "util/machine.h"

namespace gp::bench {
namespace {

constexpr const char* kDefaultMap = GRAPHPROX_SOURCE_DIR
    "/data/robot-runners/warehouse.domain/maps/warehouse_long_corridor_large.map";

struct Row {
  int robots = 0;
  std::string method;
  MethodSummary summary;
};

}  // namespace

int run_bench_lifelong(const BenchLifelongArgs& a) {
  configure_torch_runtime(a.threads);
  RunSetup setup;
  setup.map_source = a.map.empty() ? kDefaultMap : a.map;
  setup.map = std::make_shared<const GridMap>(read_movingai_map(setup.map_source));
  setup.sim.lifelong_goals = true;
  setup.sim.max_steps = a.steps;
  std::printf(
      "Lifelong, uniform free-cell goals, on %s (%dx%d, %d free cells), %d steps, %d "
      "thread%s, %s\n",
      setup.map_source.c_str(), setup.map->width(), setup.map->height(), setup.map->num_nodes(),
      a.steps, a.threads, a.threads == 1 ? "" : "s", machine_description().c_str());
  std::vector<Row> rows;
  for (const int robots : a.robots) {
    set_robots(setup, robots, "--robots", 0);
    EvalOptions options;
    options.episodes = 1;
    options.seed = a.seed;
    std::vector<std::unique_ptr<Controller>> methods;
    methods.push_back(std::make_unique<PibtController>());
    if (!a.policy.empty()) {
      PolicySampling plain;
      methods.push_back(std::make_unique<LearnedController>("graphprox", a.policy, plain));
      PolicySampling guided;
      guided.pibt = true;
      methods.push_back(std::make_unique<LearnedController>("graphprox+pibt", a.policy, guided));
    }
    for (auto& c : methods) {
      Row row{robots, c->name(), evaluate(setup, *c, options)};
      // solve s is the episode's set-up (distance tables for every robot);
      // decision ms is the mean over its steps.
      std::printf("  %5d robots, %-14s %9.1f ms per step, %7.2f goals per step, set-up %.1f s\n",
                  robots, row.method.c_str(), row.summary.decision_ms.mean,
                  row.summary.throughput.mean, row.summary.solve_s.mean);
      std::fflush(stdout);
      rows.push_back(std::move(row));
    }
  }
  if (!a.json_path.empty()) {
    JsonWriter w;
    w.begin_object().key("map").value(setup.map_source).key("steps").value(a.steps);
    w.key("threads").value(a.threads).key("machine").value(machine_description());
    w.key("rows").begin_array();
    for (const Row& r : rows) {
      w.begin_object().key("robots").value(r.robots).key("method").value(r.method);
      w.key("ms_per_step").value(r.summary.decision_ms.mean);
      w.key("goals_per_step").value(r.summary.throughput.mean);
      w.key("setup_s").value(r.summary.solve_s.mean);
      w.end_object();
    }
    w.end_array().end_object();
    write_json_output(a.json_path, w.str());
  }
  return 0;
}

}  // namespace gp::bench
