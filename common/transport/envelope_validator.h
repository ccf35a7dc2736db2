#pragma once
// Receive-side checks of an envelope before its payload is parsed: size
// limit of the kind, run id, kind, and the sender's sequence numbers. Pure
// logic (no DDS), so every rule is testable on its own.

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include "transport/receive_counters.h"
#include "wire.pb.h"

namespace gp::transport {

namespace proto = ::graphprox::proto;

struct EnvelopeView {
  std::string_view run_id;
  std::string_view sender_id;
  uint64_t sequence = 0;
  int32_t kind = 0;
  size_t payload_size = 0;
  uint64_t writer = 0;  // DDS publication handle: one sequence stream per writer
};

class EnvelopeValidator {
 public:
  EnvelopeValidator(std::string run_id, proto::PayloadKind kind, uint64_t max_payload_bytes,
                    ReceiveCounters& counters)
      : run_id_(std::move(run_id)),
        kind_(kind),
        max_bytes_(max_payload_bytes),
        counters_(counters) {}

  // True when the payload should be parsed. Otherwise the reason was
  // counted. Checks in order: oversize, run_id, unknown/wrong kind,
  // malformed (sequence 0), duplicate (the sender's last sequence number
  // again), reordered (below it); a gap is counted and the sample kept.
  // Sequence numbers are tracked per writer, so a restarted sender (a new
  // DDS writer) starts afresh; the first sample seen from a writer is never
  // a gap (a volatile reader that joins late misses the earlier ones).
  bool admit(const EnvelopeView& e);

 private:
  std::string run_id_;
  proto::PayloadKind kind_;
  uint64_t max_bytes_;
  ReceiveCounters& counters_;
  std::unordered_map<uint64_t, uint64_t> last_sequence_;  // by writer
};

}  // namespace gp::transport
