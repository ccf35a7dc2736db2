#pragma once
// The pure part of receiving one envelope: the receive checks
// (envelope_validator.h), then the parse of its payload. The DDS reader calls
// it for every sample with data; the envelope fuzzer (fuzz/) drives it with
// arbitrary fields and bytes.

#include <cstddef>

#include "transport/envelope_validator.h"
#include "transport/receive_counters.h"

namespace google::protobuf {
class MessageLite;
}

namespace gp::transport {

// True when the envelope was admitted and `payload` (view.payload_size bytes)
// parsed into `out`; counted as accepted. Otherwise the reason was counted
// (by the validator, or kMalformed when the payload does not parse) and
// `out` holds nothing to use.
bool decode_envelope(EnvelopeValidator& validator, ReceiveCounters& counters,
                     const EnvelopeView& view, const void* payload,
                     google::protobuf::MessageLite& out);

}  // namespace gp::transport
