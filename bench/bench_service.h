#pragma once
// Benchmarks of the running services (real processes over DDS on loopback,
// this host's own domain):
//  * flood: a graphprox-learner flooded by synthetic actors (copies of this
//    executable writing real chunks as fast as DDS takes them, labelled with
//    the learner's current version) for a fixed time. Reports the learner's
//    peak resident memory and the accounting: every chunk sent was received
//    or refused by the transport, and every chunk received was trained on or
//    dropped with a reason (queue_full when the learner did not keep up).
//  * soak: a learner and N actors training for a fixed time; the resident
//    memory of every process sampled at a fixed period, with the growth over
//    the second half of the run.
// Print, assert nothing; --json for the tests and the closing notes.

#include <cstdint>
#include <string>

#include "bench/chunk_publisher.h"

namespace gp::bench {

struct BenchFloodArgs {
  std::string config;  // empty = configs/warehouse40-30.textproto
  int publishers = 16;
  double seconds = 10.0;
  std::string json_path;
  bool publish = false;  // the publisher child (started by the command itself)
  PublisherArgs publisher;
};

struct BenchSoakArgs {
  std::string config;  // empty = configs/warehouse40-30.textproto
  int actors = 2;
  double seconds = 600.0;
  double sample_period_s = 10.0;
  std::string json_path;
};

int run_bench_flood(const BenchFloodArgs& args);
int run_bench_soak(const BenchSoakArgs& args);

}  // namespace gp::bench
