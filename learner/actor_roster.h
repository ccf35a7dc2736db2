#pragma once
// The learner's view of its actors, built from their heartbeats: who joined,
// who came back as a new process under the same id (a restart), and who has
// been silent for longer than the actor timeout (lost, until its next
// heartbeat). Each change is logged once. Thread-safe: the receive thread
// records heartbeats while the training loop reports the roster in Status.

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>

#include "wire.pb.h"

namespace gp {

class ActorRoster {
 public:
  using Clock = std::chrono::steady_clock;

  explicit ActorRoster(double timeout_s) : timeout_s_(timeout_s) {}

  void heard(graphprox::proto::Heartbeat heartbeat, Clock::time_point now = Clock::now());
  // Fills Status.actors, actors_alive, actors_lost and actor_restarts; an
  // actor silent for timeout_s is reported (and logged) as lost.
  void report(graphprox::proto::Status& status, Clock::time_point now = Clock::now());

 private:
  struct Actor {
    Clock::time_point seen;
    graphprox::proto::Heartbeat last;
    uint32_t restarts = 0;  // heartbeats from a new process under the same id
    bool lost = false;      // reported lost; cleared by its next heartbeat
  };

  const double timeout_s_;
  std::mutex mutex_;
  std::map<uint32_t, Actor> actors_;  // by actor id
};

}  // namespace gp
