#include "learner/chunk_ingest.h"

#include <spdlog/spdlog.h>

namespace gp {

size_t ChunkIngest::take_from(transport::TrajectoryReader& reader, size_t max, double timeout_s) {
  auto taken = reader.take_all(max, timeout_s);
  for (auto& r : taken) offer(std::move(r.message));
  return taken.size();
}

uint32_t chunk_rank(const graphprox::proto::TrajectoryChunk& chunk, uint32_t world_size) {
  return (chunk.actor_id() + chunk.env_id()) % world_size;
}

void ChunkIngest::offer(graphprox::proto::TrajectoryChunk chunk) {
  if (world_size_ > 1 && chunk_rank(chunk, world_size_) != rank_) return;  // another rank's
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++received_;
    ++received_by_actor_[chunk.actor_id()];
  }
  if (const auto rejection = validator_.check(chunk)) {
    drops_.add(rejection->reason);
    spdlog::debug("dropped a chunk of actor {}: {}", chunk.actor_id(), rejection->detail);
    return;
  }
  if (chunk.policy_version() > newest_version_.load()) {
    drops_.add(DropReason::kFuture);
    return;
  }
  queue_.push(std::move(chunk));  // a chunk pushed out is the queue's to count
}

uint64_t ChunkIngest::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

std::map<uint32_t, uint64_t> ChunkIngest::received_by_actor() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_by_actor_;
}

std::map<std::string, uint64_t> ChunkIngest::dropped() const {
  std::map<std::string, uint64_t> out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    out = earlier_dropped_;
  }
  drops_.add_to(out);
  queue_.drops().add_to(out);
  return out;
}

void ChunkIngest::report(graphprox::proto::Status& status) const {
  status.set_chunks_received(received());
  for (const auto& [reason, n] : dropped()) (*status.mutable_dropped())[reason] += n;
}

std::string ChunkIngest::describe_received_by_actor() const {
  std::string out;
  for (const auto& [actor, n] : received_by_actor())
    out += (out.empty() ? "" : ", ") + std::to_string(actor) + ": " + std::to_string(n);
  return out.empty() ? "none" : out;
}

void ChunkIngest::restore(uint64_t received, const std::map<std::string, uint64_t>& dropped) {
  std::lock_guard<std::mutex> lock(mutex_);
  received_ = received;
  earlier_dropped_ = dropped;
}

}  // namespace gp
