#pragma once
// graphprox bench learner: what limits training throughput. Three figures on
// one config (default configs/warehouse40-30.textproto):
//  * train: robot-transitions per second of a PPO update on a real batch
//    (ppo.batch_chunks chunks collected by a RolloutWorker), and the
//    rollout's env-steps per second of one actor for comparison;
//  * ingest: chunks per second the learner's receive path (DDS take, parse,
//    ChunkValidator, IngestQueue) takes from synthetic publisher processes,
//    against the raw DDS rate (take and parse only) of the same publishers;
//  * end to end: `graphprox train` with each given number of actors for a
//    fixed wall time, env-steps and robot-transitions trained per second.
// Prints, asserts nothing. Only built with GRAPHPROX_WITH_TORCH.

#include <cstdint>
#include <string>
#include <vector>

#include "bench/chunk_publisher.h"

namespace gp::bench {

struct BenchLearnerArgs {
  std::string config;                // empty = configs/warehouse40-30.textproto
  int updates = 3;                   // timed PPO updates
  double ingest_seconds = 3.0;       // publishing time per ingest phase
  int publishers = 2;                // synthetic publisher processes
  std::vector<int> actors = {1, 2};  // end-to-end runs
  double e2e_seconds = 90.0;         // wall time of each end-to-end run; 0 skips them
  std::string json_path;             // also write the figures as JSON

  // The publisher child process (started by the command itself).
  bool publish = false;
  PublisherArgs publisher;
};

int run_bench_learner(const BenchLearnerArgs& args);

}  // namespace gp::bench
