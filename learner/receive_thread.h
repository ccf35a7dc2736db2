#pragma once
// The learner's receive thread: takes trajectory chunks into the ingest,
// heartbeats into the actor roster, and watches other learners' statuses on
// the partition. Should an older learner turn up (learner/rival_learners.h),
// this one is displaced: displaced() turns true and the training loop ends.
// A younger one is only logged, once. Runs from construction until stop().

#include <atomic>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "learner/actor_roster.h"
#include "learner/chunk_ingest.h"
#include "learner/rival_learners.h"
#include "transport/dds_node.h"

namespace gp {

class ReceiveThread {
 public:
  // watch_rivals = false: statuses are not read (learner ranks other than 0,
  // which see rank 0's status).
  ReceiveThread(transport::DdsNode& node, ChunkIngest& ingest, ActorRoster& roster,
                LearnerIdentity self, bool watch_rivals = true);
  ~ReceiveThread() { stop(); }
  ReceiveThread(const ReceiveThread&) = delete;
  ReceiveThread& operator=(const ReceiveThread&) = delete;

  // Ends the thread and waits for it; nothing is taken after it returns.
  void stop();
  bool displaced() const { return displaced_.load(); }
  // The older learner that holds the run, once displaced().
  std::optional<LearnerIdentity> displaced_by() const;

 private:
  void loop(transport::DdsNode& node, ChunkIngest& ingest, ActorRoster& roster);
  void watch_rivals(transport::StatusReader& statuses, RivalWatch& watch);

  const LearnerIdentity self_;
  const bool watch_rivals_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> displaced_{false};
  mutable std::mutex mutex_;
  std::optional<LearnerIdentity> displaced_by_;  // under mutex_
  std::set<uint64_t> warned_;                    // younger rivals already logged
  std::thread thread_;
};

}  // namespace gp
