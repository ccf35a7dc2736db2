#include "learner/rival_learners.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <random>

#include "util/clock.h"
#include "util/input_error.h"
#include "util/machine.h"

namespace gp {
namespace {

std::string utc_of_unix_ms(uint64_t ms) {
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

LearnerIdentity this_learner(const std::string& run_dir) {
  LearnerIdentity me;
  me.set_host(host_name());
  me.set_pid(static_cast<uint32_t>(getpid()));
  std::random_device rd;
  uint64_t instance = 0;
  while (instance == 0) instance = (static_cast<uint64_t>(rd()) << 32) ^ rd();
  me.set_instance(instance);
  me.set_started_unix_ms(
      static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count()));
  me.set_run_dir(run_dir);
  return me;
}

bool is_rival(const graphprox::proto::Status& status, const LearnerIdentity& self) {
  return status.has_learner() && status.learner().instance() != 0 &&
         status.learner().instance() != self.instance() && !status.finished();
}

bool keeps_run(const LearnerIdentity& a, const LearnerIdentity& b) {
  if (a.started_unix_ms() != b.started_unix_ms()) return a.started_unix_ms() < b.started_unix_ms();
  return a.instance() < b.instance();
}

std::string describe(const LearnerIdentity& learner) {
  return "pid " + std::to_string(learner.pid()) + " on host " + learner.host() +
         ", running since " + utc_of_unix_ms(learner.started_unix_ms()) + ", run dir " +
         learner.run_dir();
}

std::optional<LearnerIdentity> RivalWatch::live_rival(const graphprox::proto::Status& status) {
  if (!is_rival(status, self_)) return std::nullopt;
  const LearnerIdentity& other = status.learner();
  const int seen = ++seen_[other.instance()];
  if (other.host() == self_.host()) {
    // ESRCH: gone; EPERM: running under another user.
    const bool running = ::kill(static_cast<pid_t>(other.pid()), 0) == 0 || errno == EPERM;
    if (!running) return std::nullopt;
    return other;
  }
  if (seen >= 2) return other;
  return std::nullopt;
}

std::optional<LearnerIdentity> find_rival(transport::StatusReader& statuses,
                                          const LearnerIdentity& self, double wait_s) {
  RivalWatch watch(self);
  const auto start = std::chrono::steady_clock::now();
  for (double left = wait_s; left > 0; left = wait_s - seconds_since(start)) {
    auto s = statuses.take(left);
    if (!s) continue;
    if (auto rival = watch.live_rival(s->message)) return rival;
  }
  return std::nullopt;
}

void refuse_rival(const LearnerIdentity& rival, const std::string& run_id,
                  const transport::DdsNode& node) {
  throw InputError("run '" + run_id + "'", 0,
                   "another learner already trains it (" + describe(rival) + ") on DDS domain " +
                       std::to_string(node.settings().domain_id) + ", partition " +
                       node.partition() +
                       ": stop that one first, or give this run another run_id or partition "
                       "(GRAPHPROX_DDS_PARTITION; `graphprox train` gives each run folder its "
                       "own)");
}

}  // namespace gp
