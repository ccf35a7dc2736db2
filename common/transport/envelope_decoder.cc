#include "transport/envelope_decoder.h"

#include <google/protobuf/message_lite.h>

#include <climits>

namespace gp::transport {

bool decode_envelope(EnvelopeValidator& validator, ReceiveCounters& counters,
                     const EnvelopeView& view, const void* payload,
                     google::protobuf::MessageLite& out) {
  if (!validator.admit(view)) return false;
  if (view.payload_size > INT_MAX ||
      !out.ParseFromArray(payload, static_cast<int>(view.payload_size))) {
    counters.add(ReceiveEvent::kMalformed);
    return false;
  }
  counters.add(ReceiveEvent::kAccepted);
  return true;
}

}  // namespace gp::transport
