#pragma once
// Another learner on this run's partition. Two learners on one run id,
// domain and partition would each take the other's actors' chunks and the
// actors would switch between their weights, silently. A learner therefore
// names itself in every status (proto LearnerIdentity), refuses to start
// while another live learner's status is on its partition, and, should two
// start at once, the younger yields to the older.

#include <map>
#include <optional>
#include <string>

#include "transport/dds_node.h"
#include "wire.pb.h"

namespace gp {

using graphprox::proto::LearnerIdentity;

// This process: host, pid, a random instance number, start time, run dir.
LearnerIdentity this_learner(const std::string& run_dir);

// True when `status` comes from a live learner other than `self` (statuses
// without an identity, such as test tools', and finished learners' are not).
bool is_rival(const graphprox::proto::Status& status, const LearnerIdentity& self);

// Of two rivals, whether `a` keeps the run: the one started first, then the
// lower instance number, so both sides reach the same verdict.
bool keeps_run(const LearnerIdentity& a, const LearnerIdentity& b);

// "pid 4242 on host h, running since 2026-12-16T14:02:11Z, run dir runs/x"
std::string describe(const LearnerIdentity& learner);

// Which rivals are alive. Statuses are transient-local, so a learner that
// was killed leaves its last status readable until its DDS lease runs out
// (10 s): a rival counts as alive once a second status of it arrives (a live
// learner sends one every status period), or at once when it is on this host
// and its pid is running.
class RivalWatch {
 public:
  explicit RivalWatch(LearnerIdentity self) : self_(std::move(self)) {}
  // The rival `status` comes from, when it is a live one.
  std::optional<LearnerIdentity> live_rival(const graphprox::proto::Status& status);

 private:
  LearnerIdentity self_;
  std::map<uint64_t, int> seen_;  // statuses per rival instance
};

// Waits `wait_s` (discovery on loopback takes well under that) for a live
// rival's status on the reader's partition; returns it when one is there.
std::optional<LearnerIdentity> find_rival(transport::StatusReader& statuses,
                                          const LearnerIdentity& self, double wait_s);

// The InputError a refused learner exits with: who holds the run, where, and
// what to do instead.
[[noreturn]] void refuse_rival(const LearnerIdentity& rival, const std::string& run_id,
                               const transport::DdsNode& node);

}  // namespace gp
