#pragma once
// graphprox bench model: the GraphProx network's inference latency, training
// throughput, size and FLOPs, against a convolution ceiling measured in the
// same run. Only built with GRAPHPROX_WITH_TORCH.

#include <string>

namespace gp::bench {

struct BenchModelArgs {
  std::string config;       // run config (map, robots); empty = configs/warehouse40-30
  double seconds = 1.0;     // measuring time per figure
  int threads = 1;          // intra-op threads (LibTorch and OpenBLAS)
  int minibatch_envs = 64;  // PPO minibatch: this many scenes x the config's robots
  int large_robots = 100;   // the second inference case
  std::string json_path;    // also write the figures as JSON
  bool profile = false;     // print the training step's time by operator
};

int run_bench_model(const BenchModelArgs& args);

}  // namespace gp::bench
