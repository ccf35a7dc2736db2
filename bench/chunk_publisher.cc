#include "bench/chunk_publisher.h"

#include <signal.h>
#include <sys/prctl.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <thread>

#include "bench/bench_config.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "util/clock.h"
#include "util/input_error.h"

namespace gp::bench {
namespace {

namespace tp = gp::transport;
using graphprox::proto::TrajectoryChunk;
using Clock = std::chrono::steady_clock;

}  // namespace

void write_chunks(const std::string& path, const std::vector<TrajectoryChunk>& chunks) {
  std::ofstream out(path, std::ios::binary);
  for (const TrajectoryChunk& c : chunks) {
    const std::string bytes = c.SerializeAsString();
    const uint32_t size = static_cast<uint32_t>(bytes.size());
    out.write(reinterpret_cast<const char*>(&size), sizeof size);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  if (!out.flush()) throw std::runtime_error("cannot write " + path);
}

std::vector<TrajectoryChunk> read_chunks(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open the chunk file");
  std::vector<TrajectoryChunk> chunks;
  uint32_t size = 0;
  while (in.read(reinterpret_cast<char*>(&size), sizeof size)) {
    std::string bytes(size, '\0');
    if (!in.read(bytes.data(), size) || !chunks.emplace_back().ParseFromString(bytes))
      throw InputError(path, 0, "chunk " + std::to_string(chunks.size()) + " is truncated");
  }
  if (chunks.empty()) throw InputError(path, 0, "holds no chunks");
  return chunks;
}

int publish_chunks(const PublisherArgs& a) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the bench
  tp::install_stop_signals();
  const RunSetup setup = load_run_config(a.config);
  std::vector<TrajectoryChunk> chunks = read_chunks(a.chunks_file);
  for (TrajectoryChunk& c : chunks) c.set_actor_id(a.actor_id);
  tp::TransportSettings settings = setup.transport;
  settings.domain_id = a.domain_id;
  tp::DdsNode node(a.run_id, "bench-publisher-" + std::to_string(a.actor_id), settings);
  tp::TrajectoryWriter writer = node.writer<TrajectoryChunk>();
  std::optional<tp::StatusReader> status;
  if (a.follow_version) status.emplace(node.reader<graphprox::proto::Status>());
  if (!writer.wait_for_readers(1, kTimeout)) return 1;
  std::cout << "ready" << std::endl;
  uint64_t sent = 0, version = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < a.seconds && !tp::stop_requested()) {
    if (status)
      for (auto s = status->take(0.0); s; s = status->take(0.0))
        version = s->message.policy_version();
    TrajectoryChunk& c = chunks[sent % chunks.size()];
    if (a.follow_version) c.set_policy_version(version);
    writer.write(c);
    ++sent;
  }
  if (!writer.wait_for_acks(kTimeout)) return 1;
  std::cout << "sent " << sent << std::endl;
  // An acknowledgement is not delivery: a sample acknowledged while the
  // reader's history is full still waits in the reader's queue, and is lost
  // if its writer leaves first. The writer stays until the bench has seen
  // every chunk arrive and stops it.
  while (!tp::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  node.shutdown();
  return 0;
}

}  // namespace gp::bench
