// graphprox bench sim (see bench_sim.h).

#include "bench/bench_sim.h"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "sim/random_walk.h"
#include "sim/vec_sim.h"
#include "util/json_writer.h"
#include "warehouse/warehouse_generator.h"

namespace gp::bench {
namespace {

using Clock = std::chrono::steady_clock;

struct SimBenchResult {
  std::string name;
  int envs = 0;
  int robots = 0;
  double agent_steps_per_s = 0;      // random-walk policy and simulator step
  double sim_agent_steps_per_s = 0;  // simulator step alone
  uint64_t episodes = 0;
};

SimBenchResult bench_sim_case(const std::string& name, const WarehouseSpec& spec, int robots,
                              int envs, double seconds) {
  auto map = std::make_shared<const GridMap>(generate_warehouse(spec));
  VecSim sims(map, SimConfig{}, std::make_unique<RandomTaskSource>(map, robots, 1), envs, 1);
  sims.reset();
  std::vector<uint8_t> actions(static_cast<size_t>(envs) * robots);
  Rng rng(7);
  const auto policy = [&] {
    for (int k = 0; k < envs; ++k)
      random_walk_actions(sims.env(k), rng, actions.data() + k * robots);
  };
  for (int i = 0; i < 200; ++i) {  // warm up caches and branch predictors
    policy();
    sims.step(actions.data());
  }
  double stepping = 0.0;
  uint64_t calls = 0;
  const uint64_t episodes_before = sims.episodes_started();
  const auto start = Clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    for (int i = 0; i < 50; ++i) {
      policy();
      const auto t0 = Clock::now();
      sims.step(actions.data());
      stepping += std::chrono::duration<double>(Clock::now() - t0).count();
    }
    calls += 50;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  SimBenchResult r;
  r.name = name;
  r.envs = envs;
  r.robots = robots;
  const double agent_steps = static_cast<double>(calls) * envs * robots;
  r.agent_steps_per_s = agent_steps / elapsed;
  r.sim_agent_steps_per_s = agent_steps / stepping;
  r.episodes = sims.episodes_started() - episodes_before;
  return r;
}

}  // namespace

int run_bench_sim(bool json, double seconds) {
  WarehouseSpec small;  // defaults: 40x40, 2-wide aisles
  WarehouseSpec large = small;
  large.width = 160;
  large.height = 60;
  std::vector<SimBenchResult> results = {
      bench_sim_case("40x40/30", small, 30, 64, seconds),
      bench_sim_case("160x60/300", large, 300, 8, seconds),
  };
  if (json) {
    JsonWriter w;
    w.begin_object();
    w.key("agent_steps_per_s").value(results[0].agent_steps_per_s);
    w.key("cases").begin_array();
    for (const auto& r : results) {
      w.begin_object().key("case").value(r.name).key("envs").value(r.envs).key("robots").value(
          r.robots);
      w.key("agent_steps_per_s").value(r.agent_steps_per_s);
      w.key("sim_only_agent_steps_per_s").value(r.sim_agent_steps_per_s);
      w.key("episodes_finished").value(static_cast<unsigned long long>(r.episodes));
      w.end_object();
    }
    w.end_array().end_object();
    std::cout << w.str() << "\n";
  } else {
    std::cout << "random-walk stepping, one thread, " << seconds << " s per case\n";
    for (const auto& r : results) {
      std::printf(
          "%-12s %3d envs x %3d robots: %8.2f M agent-steps/s (policy + step), %8.2f M "
          "(step only), %llu episodes\n",
          r.name.c_str(), r.envs, r.robots, r.agent_steps_per_s / 1e6,
          r.sim_agent_steps_per_s / 1e6, static_cast<unsigned long long>(r.episodes));
    }
  }
  return 0;
}

}  // namespace gp::bench
