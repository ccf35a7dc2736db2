#pragma once
// What a reader did with the samples it took, by reason. Thread-safe: the
// reader's thread counts, anyone (the learner's status) reads.

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <string>

namespace gp::transport {

enum class ReceiveEvent {
  kAccepted,     // parsed and handed to the caller
  kOversize,     // payload above the kind's limit: dropped
  kRunId,        // envelope of another run: dropped
  kUnknownKind,  // kind is not a PayloadKind: dropped
  kWrongKind,    // a PayloadKind, but not the one this topic carries: dropped
  kMalformed,    // payload does not parse, or sequence number 0: dropped
  kDuplicate,    // sequence number equal to the sender's last: dropped
  kReordered,    // sequence number below the sender's last (late or replayed): dropped
  kGap,          // sequence numbers skipped (counts the missing ones); the sample is kept
};
inline constexpr int kReceiveEvents = 9;

// "accepted", "oversize", "run_id", "unknown_kind", "wrong_kind", "malformed",
// "duplicate", "reordered", "gap".
const char* receive_event_name(ReceiveEvent event);

// Counts per value of an enum whose values are 0..N-1 (ReceiveEvent here,
// DropReason in drop_reason.h). Thread-safe: one thread counts, any reads.
template <class Event, int N>
class EventCounts {
 public:
  void add(Event event, uint64_t n = 1) {
    counts_[static_cast<int>(event)].fetch_add(n, std::memory_order_relaxed);
  }
  uint64_t get(Event event) const {
    return counts_[static_cast<int>(event)].load(std::memory_order_relaxed);
  }

 private:
  std::array<std::atomic<uint64_t>, N> counts_{};
};

class ReceiveCounters : public EventCounts<ReceiveEvent, kReceiveEvents> {
 public:
  // Every event by name, zeros included.
  std::map<std::string, uint64_t> snapshot() const;
};

// Adds b's counts into a.
void add_counts(std::map<std::string, uint64_t>& a, const std::map<std::string, uint64_t>& b);

}  // namespace gp::transport
