#include "learner/actor_roster.h"

#include <spdlog/spdlog.h>

namespace gp {

void ActorRoster::heard(graphprox::proto::Heartbeat h, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, first] = actors_.try_emplace(h.actor_id());
  Actor& a = it->second;
  if (!first && a.last.pid() != h.pid()) {
    ++a.restarts;
    spdlog::info("actor {} is back as pid {} on {} ({} restarts)", h.actor_id(), h.pid(), h.host(),
                 a.restarts);
  } else if (first) {
    spdlog::info("actor {} joined: host {}, pid {}", h.actor_id(), h.host(), h.pid());
  }
  if (a.lost) spdlog::info("actor {} is alive again", h.actor_id());
  a.lost = false;
  a.seen = now;
  a.last = std::move(h);
}

void ActorRoster::report(graphprox::proto::Status& s, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(mutex_);
  uint32_t alive = 0, lost = 0;
  uint64_t restarts = 0;
  double density_sum = 0;
  for (auto& [id, a] : actors_) {
    const double silent = std::chrono::duration<double>(now - a.seen).count();
    if (silent >= timeout_s_ && !a.lost) {
      a.lost = true;
      spdlog::warn("actor {} (pid {} on {}) lost: no heartbeat for {:.1f} s", id, a.last.pid(),
                   a.last.host(), silent);
    }
    graphprox::proto::ActorState* out = s.add_actors();
    out->set_actor_id(id);
    out->set_host(a.last.host());
    out->set_pid(a.last.pid());
    out->set_alive(silent < timeout_s_);
    out->set_silent_s(silent);
    out->set_policy_version(a.last.policy_version());
    out->set_state(out->alive() ? a.last.state() : graphprox::proto::lost);
    out->set_restarts(a.restarts);
    out->set_env_steps_per_s(a.last.env_steps_per_s());
    out->set_chunks_sent(a.last.chunks_sent());
    out->set_idle_share(a.last.idle_share());
    out->set_idle_s(a.last.idle_s());
    ++(out->alive() ? alive : lost);
    if (out->alive()) density_sum += a.last.density_bound();
    restarts += a.restarts;
  }
  s.set_actors_alive(alive);
  s.set_density_bound(alive ? density_sum / alive : 0.0);
  s.set_actors_lost(lost);
  s.set_actor_restarts(restarts);
}

}  // namespace gp
