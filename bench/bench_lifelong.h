#pragma once
// graphprox bench lifelong: milliseconds per decision step and goals per step
// of PIBT and a learned policy in lifelong mode on a large warehouse, on one
// core (issue 21's 10,000-robot figure).

#include <cstdint>
#include <string>
#include <vector>

namespace gp::bench {

struct BenchLifelongArgs {
  std::string map;  // default: the Robot Runners warehouse in data/robot-runners
  std::vector<int> robots = {1000, 10000};
  int steps = 20;
  std::string policy;  // empty: PIBT only
  int threads = 1;
  uint64_t seed = 1;
  std::string json_path;
};

int run_bench_lifelong(const BenchLifelongArgs& args);

}  // namespace gp::bench
