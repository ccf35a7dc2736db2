#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gp::bench {

struct BenchPlannersArgs {
  std::vector<int> cbs_robots = {10, 20, 30, 50, 100};
  std::vector<int> pibt_robots = {100, 300, 1000};
  // LaCAM on the MovingAI warehouse, first N rows of random-1..instances.scen.
  std::vector<int> lacam_robots = {100, 300, 1000};
  std::vector<std::string> lacam_rules = {"standard", "stay"};  // goal rules to run LaCAM under
  int instances = 5;
  double time_limit_s = 60.0;
  uint64_t seed = 1;
  std::string json_path;
};

int run_bench_planners(const BenchPlannersArgs& args);

}  // namespace gp::bench
