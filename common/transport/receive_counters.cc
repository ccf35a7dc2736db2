#include "transport/receive_counters.h"

namespace gp::transport {

const char* receive_event_name(ReceiveEvent event) {
  switch (event) {
    case ReceiveEvent::kAccepted:
      return "accepted";
    case ReceiveEvent::kOversize:
      return "oversize";
    case ReceiveEvent::kRunId:
      return "run_id";
    case ReceiveEvent::kUnknownKind:
      return "unknown_kind";
    case ReceiveEvent::kWrongKind:
      return "wrong_kind";
    case ReceiveEvent::kMalformed:
      return "malformed";
    case ReceiveEvent::kDuplicate:
      return "duplicate";
    case ReceiveEvent::kReordered:
      return "reordered";
    case ReceiveEvent::kGap:
      return "gap";
  }
  return "?";
}

std::map<std::string, uint64_t> ReceiveCounters::snapshot() const {
  std::map<std::string, uint64_t> out;
  for (int i = 0; i < kReceiveEvents; ++i) {
    const auto event = static_cast<ReceiveEvent>(i);
    out[receive_event_name(event)] = get(event);
  }
  return out;
}

void add_counts(std::map<std::string, uint64_t>& a, const std::map<std::string, uint64_t>& b) {
  for (const auto& [name, n] : b) a[name] += n;
}

}  // namespace gp::transport
