#pragma once
// The learner's bounded inbox of validated trajectory chunks, between the
// receive thread (DDS) and the training loop.
//
// Policy when full: drop the OLDEST chunk (counted as queue_full). The
// oldest chunk is the most off-policy one, and it would most likely be
// dropped as stale anyway; refusing new chunks instead would starve the
// learner of fresh data while old data ages. Back-pressure proper happens one
// step earlier: the receive thread keeps taking from DDS while training runs,
// so actors' reliable writes never block on a busy learner. Chunks still
// queued when the queue closes are dropped too, counted as at_shutdown.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "transport/drop_reason.h"
#include "wire.pb.h"

namespace gp {

class IngestQueue {
 public:
  explicit IngestQueue(size_t capacity) : capacity_(capacity ? capacity : 1) {}

  // Adds a chunk; returns the number of chunks dropped to make room (0 or 1).
  int push(graphprox::proto::TrajectoryChunk chunk) {
    std::lock_guard<std::mutex> lock(mutex_);
    int dropped = 0;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped;
      drops_.add(DropReason::kQueueFull);
    }
    queue_.push_back(std::move(chunk));
    last_push_ = std::chrono::steady_clock::now();
    ready_.notify_one();
    return dropped;
  }

  // Waits up to `timeout` until `count` chunks are queued, then moves them
  // out (oldest first). Returns an empty vector on timeout or close().
  std::vector<graphprox::proto::TrajectoryChunk> pop(size_t count,
                                                     std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait_for(lock, timeout, [&] { return closed_ || queue_.size() >= count; });
    std::vector<graphprox::proto::TrajectoryChunk> out;
    if (closed_ || queue_.size() < count) return out;
    out.reserve(count);
    for (size_t i = 0; i < count; ++i) {
      out.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
    return out;
  }

  // Ends the queue: pop() returns nothing from now on, and the chunks still
  // queued are dropped (at_shutdown).
  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    drops_.add(DropReason::kAtShutdown, queue_.size());
    queue_.clear();
    closed_ = true;
    ready_.notify_all();
  }

  size_t size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }
  size_t capacity() const { return capacity_; }
  std::chrono::steady_clock::time_point last_push() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_push_;
  }
  // Chunks dropped because the queue was full.
  uint64_t dropped() const { return drops_.get(DropReason::kQueueFull); }
  const DropCounts& drops() const { return drops_; }

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<graphprox::proto::TrajectoryChunk> queue_;
  DropCounts drops_;
  std::chrono::steady_clock::time_point last_push_{};
  bool closed_ = false;
};

}  // namespace gp
