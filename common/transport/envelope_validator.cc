#include "transport/envelope_validator.h"

namespace gp::transport {

bool EnvelopeValidator::admit(const EnvelopeView& e) {
  if (e.payload_size > max_bytes_) {
    counters_.add(ReceiveEvent::kOversize);
    return false;
  }
  if (e.run_id != run_id_) {
    counters_.add(ReceiveEvent::kRunId);
    return false;
  }
  if (!proto::PayloadKind_IsValid(e.kind) || e.kind == proto::PAYLOAD_UNKNOWN) {
    counters_.add(ReceiveEvent::kUnknownKind);
    return false;
  }
  if (e.kind != kind_) {
    counters_.add(ReceiveEvent::kWrongKind);
    return false;
  }
  if (e.sequence == 0) {
    counters_.add(ReceiveEvent::kMalformed);
    return false;
  }
  auto [it, first] = last_sequence_.try_emplace(e.writer, e.sequence);
  if (!first) {
    if (e.sequence <= it->second) {
      counters_.add(e.sequence == it->second ? ReceiveEvent::kDuplicate : ReceiveEvent::kReordered);
      return false;
    }
    if (e.sequence > it->second + 1) counters_.add(ReceiveEvent::kGap, e.sequence - it->second - 1);
    it->second = e.sequence;
  }
  return true;
}

}  // namespace gp::transport
