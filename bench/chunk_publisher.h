#pragma once
// Synthetic actors for the benchmarks: real trajectory chunks (from a
// RolloutWorker) saved to a file, and the publisher process that writes them
// over DDS as fast as the reader takes them, under its own actor id, for a
// fixed time. It prints "ready" once a reader matches and "sent N" once every
// chunk is acknowledged, then keeps its writer until SIGTERM.

#include <cstdint>
#include <string>
#include <vector>

#include "wire.pb.h"

namespace gp::bench {

struct PublisherArgs {
  std::string config;  // the run config (transport settings)
  std::string chunks_file;
  std::string run_id;
  uint32_t domain_id = 0;
  uint32_t actor_id = 0;
  double seconds = 3.0;
  // Label every chunk with the newest policy version on the status topic
  // (a learner is running), so the learner trains on them instead of
  // refusing them as "future".
  bool follow_version = false;
};

void write_chunks(const std::string& path,
                  const std::vector<graphprox::proto::TrajectoryChunk>& chunks);
// Throws InputError for a missing, empty or truncated file.
std::vector<graphprox::proto::TrajectoryChunk> read_chunks(const std::string& path);

// The publisher process's main; exit status 1 when no reader matched or the
// acknowledgements did not come.
int publish_chunks(const PublisherArgs& a);

}  // namespace gp::bench
