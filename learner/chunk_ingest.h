#pragma once
// The learner's receive path, shared by graphprox-learner and `graphprox
// bench learner`: every chunk taken from DDS is counted, validated
// (ChunkValidator), refused when it claims a policy version the learner never
// published (future), and queued (IngestQueue drops the oldest when full).
// The validator's and the future refusals are counted here, the queue's by
// the queue; dropped() reports both. Thread-safe: one thread ingests while
// another reads the counters.

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "learner/chunk_validator.h"
#include "learner/ingest_queue.h"
#include "transport/reader.h"

namespace gp {

// The learner rank that trains a chunk: its actor's and environment's ids
// spread over the ranks, so every actor's environments are shared among them.
uint32_t chunk_rank(const graphprox::proto::TrajectoryChunk& chunk, uint32_t world_size);

class ChunkIngest {
 public:
  ChunkIngest(const GridMap& map, uint64_t model_hash, int robots, int chunk_steps,
              IngestQueue& queue)
      : validator_(map, model_hash, robots, chunk_steps), queue_(queue) {}
  ChunkIngest(ChunkValidator validator, IngestQueue& queue)
      : validator_(std::move(validator)), queue_(queue) {}

  // Takes up to `max` chunks (waiting up to timeout_s for the first) and
  // offers each; returns how many were taken.
  size_t take_from(transport::TrajectoryReader& reader, size_t max, double timeout_s);
  // One chunk: validated, version-checked, queued or counted as dropped.
  void offer(graphprox::proto::TrajectoryChunk chunk);

  // Learner ranks: only the chunks of `rank` (chunk_rank) are taken, others
  // are left to their ranks, uncounted. Before the first offer.
  void set_rank(uint32_t rank, uint32_t world_size) {
    rank_ = rank;
    world_size_ = world_size;
  }
  // The newest version the learner has published; newer chunks are future.
  void set_newest_version(uint64_t v) { newest_version_.store(v); }

  uint64_t received() const;
  // Chunks received per actor id since this process started (not restored on
  // resume): shows which actors reached the learner, e.g. across hosts.
  std::map<uint32_t, uint64_t> received_by_actor() const;
  // Refusals by reason: this ingest's, its queue's and those of the earlier
  // legs of a resumed run (whoever counted them).
  std::map<std::string, uint64_t> dropped() const;
  // Status.chunks_received, and dropped() added into Status.dropped.
  void report(graphprox::proto::Status& status) const;
  // "1: 40, 2: 38" (actor id: chunks), or "none".
  std::string describe_received_by_actor() const;
  // Continues the counts of a resumed run: chunks received, drops by reason.
  void restore(uint64_t received, const std::map<std::string, uint64_t>& dropped);

 private:
  const ChunkValidator validator_;
  IngestQueue& queue_;
  std::atomic<uint64_t> newest_version_{0};
  uint32_t rank_ = 0, world_size_ = 1;
  mutable std::mutex mutex_;
  uint64_t received_ = 0;
  std::map<uint32_t, uint64_t> received_by_actor_;
  DropCounts drops_;
  std::map<std::string, uint64_t> earlier_dropped_;  // of the legs before a resume
};

}  // namespace gp
