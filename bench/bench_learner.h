#pragma once
// graphprox bench learner: what limits training throughput. Three figures on
// one config (default configs/warehouse40-30.textproto):
//  * train: robot-transitions per second of a PPO update on a real batch
//    (ppo.batch_chunks chunks collected by a RolloutWorker), and the
//    rollout's env-steps per second of one actor for comparison;
//  * ingest: chunks per second the learner's receive path (DDS take, parse,
//    ChunkValidator, IngestQueue) takes from synthetic publisher processes,
//    against the raw DDS rate (take and parse only) of the same publishers;
//  * ranks: the same update as data-parallel learner ranks (processes
//    joined by c10d ProcessGroupGloo on 127.0.0.1), each on its
//    share of the batch: the update time, the time inside the collectives
//    (gradient all-reduces and statistics), the ratio of communication to
//    computation, and the speed-up projected at 8 and 32 ranks from these
//    figures and a stated network (--net-latency-us, --net-gbit), each rank
//    keeping its share of the batch;
//  * end to end: `graphprox train` with each given number of actors for a
//    fixed wall time, env-steps and robot-transitions trained per second;
//    then with --compare-actors actors: asynchronous collection (each actor
//    collects up to ppo.max_policy_lag times per version, at least 2), and
//    --learners ranks, synchronous and asynchronous.
// Prints, asserts nothing. Only built with GRAPHPROX_WITH_TORCH.

#include <cstdint>
#include <string>
#include <vector>

#include "bench/chunk_publisher.h"

namespace gp::bench {

struct BenchLearnerArgs {
  std::string config;                   // empty = configs/warehouse40-30.textproto
  int updates = 3;                      // timed PPO updates
  double ingest_seconds = 3.0;          // publishing time per ingest phase
  int publishers = 2;                   // synthetic publisher processes
  std::vector<int> actors = {1, 2, 4};  // synchronous one-learner end-to-end runs
  int compare_actors = 2;               // actors of the async and ranks runs (0 skips them)
  int learners = 2;                     // ranks of the ranks phase and runs (1 skips them)
  double net_latency_us = 30.0;         // the projection's network: latency per message
  double net_gbit = 10.0;               // and bandwidth
  double e2e_seconds = 90.0;            // wall time of each end-to-end run; 0 skips them
  std::string json_path;                // also write the figures as JSON

  // The child processes the command starts: a publisher, or a learner rank
  // of the ranks phase (rank_child >= 0; chunks in publisher.chunks_file).
  int rank_child = -1;
  std::string rendezvous;
  bool publish = false;
  PublisherArgs publisher;
};

int run_bench_learner(const BenchLearnerArgs& args);

}  // namespace gp::bench
