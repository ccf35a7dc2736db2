#pragma once
// A test's own view of a running training: it joins the run on DDS like
// `graphprox monitor` and keeps the newest status and each actor's newest
// heartbeat. Every wait is bounded.

#include <chrono>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "transport/dds_node.h"
#include "wire.pb.h"

namespace gp::test {

class RunWatcher {
 public:
  RunWatcher(const std::string& run_id, uint32_t domain)
      : node_(run_id, "test-watcher", settings(domain)),
        status_(node_.reader<graphprox::proto::Status>()),
        heartbeats_(node_.reader<graphprox::proto::Heartbeat>()) {}

  // Takes what arrived (waiting up to timeout_s for a status).
  void poll(double timeout_s = 0.1) {
    for (auto s = status_.take(timeout_s); s; s = status_.take(0.0)) status = std::move(s->message);
    for (auto& h : heartbeats_.take_all(256, 0.0)) {
      last_heartbeat[h.message.actor_id()] = h.message;
      if (on_heartbeat) on_heartbeat(h.message);
    }
  }

  // Polls until `done` holds for the newest status; false after timeout_s.
  bool wait_status(const std::function<bool(const graphprox::proto::Status&)>& done,
                   double timeout_s) {
    return wait([&] { return status && done(*status); }, timeout_s);
  }

  // Polls until `done` holds for some heartbeat as it arrives.
  std::optional<graphprox::proto::Heartbeat> wait_heartbeat(
      const std::function<bool(const graphprox::proto::Heartbeat&)>& done, double timeout_s) {
    std::optional<graphprox::proto::Heartbeat> found;
    on_heartbeat = [&](const graphprox::proto::Heartbeat& h) {
      if (!found && done(h)) found = h;
    };
    wait([&] { return found.has_value(); }, timeout_s);
    on_heartbeat = nullptr;
    return found;
  }

  bool wait(const std::function<bool()>& done, double timeout_s) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < deadline) {
      poll();
      if (done()) return true;
    }
    return false;
  }

  // The newest status's entry for an actor, if it lists it.
  std::optional<graphprox::proto::ActorState> actor(uint32_t id) const {
    if (status)
      for (const auto& a : status->actors())
        if (a.actor_id() == id) return a;
    return std::nullopt;
  }

  std::optional<graphprox::proto::Status> status;
  std::map<uint32_t, graphprox::proto::Heartbeat> last_heartbeat;

 private:
  static transport::TransportSettings settings(uint32_t domain) {
    transport::TransportSettings s;
    s.domain_id = domain;
    return s;
  }

  transport::DdsNode node_;
  transport::StatusReader status_;
  transport::HeartbeatReader heartbeats_;
  std::function<void(const graphprox::proto::Heartbeat&)> on_heartbeat;
};

}  // namespace gp::test
