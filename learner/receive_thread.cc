#include "learner/receive_thread.h"

#include <spdlog/spdlog.h>

namespace gp {

ReceiveThread::ReceiveThread(transport::DdsNode& node, ChunkIngest& ingest, ActorRoster& roster,
                             LearnerIdentity self, bool watch_rivals)
    : self_(std::move(self)),
      watch_rivals_(watch_rivals),
      thread_([this, &node, &ingest, &roster] { loop(node, ingest, roster); }) {}

void ReceiveThread::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

std::optional<LearnerIdentity> ReceiveThread::displaced_by() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return displaced_by_;
}

void ReceiveThread::loop(transport::DdsNode& node, ChunkIngest& ingest, ActorRoster& roster) {
  transport::TrajectoryReader chunks = node.reader<graphprox::proto::TrajectoryChunk>();
  transport::HeartbeatReader heartbeats = node.reader<graphprox::proto::Heartbeat>();
  transport::StatusReader statuses = node.reader<graphprox::proto::Status>();
  RivalWatch watch(self_);
  while (!stop_.load()) {
    ingest.take_from(chunks, 64, 0.05);
    if (watch_rivals_) watch_rivals(statuses, watch);
    for (auto& h : heartbeats.take_all(256, 0.0)) roster.heard(std::move(h.message));
  }
}

// Statuses of other live learners on the partition: the younger of two yields.
void ReceiveThread::watch_rivals(transport::StatusReader& statuses, RivalWatch& watch) {
  for (auto& s : statuses.take_all(16, 0.0)) {
    const std::optional<LearnerIdentity> rival = watch.live_rival(s.message);
    if (!rival) continue;
    if (keeps_run(self_, *rival)) {
      if (warned_.insert(rival->instance()).second)
        spdlog::warn("another learner ({}) joined this run's partition; it is younger and yields",
                     describe(*rival));
    } else if (!displaced_.load()) {
      std::lock_guard<std::mutex> lock(mutex_);
      displaced_by_ = *rival;
      displaced_.store(true);
    }
  }
}

}  // namespace gp
