// Envelopes off the wire: a receiver of one payload kind (picked by the first
// byte) takes a sequence of envelopes whose fields and payload come from the
// input, through transport::decode_envelope, the function the DDS reader
// runs on every sample. Checks that every envelope is counted exactly once.

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "fuzz_setting.h"
#include "transport/envelope_decoder.h"
#include "transport_settings/transport_settings.h"
#include "wire.pb.h"

namespace {

namespace proto = ::graphprox::proto;
using gp::transport::ReceiveCounters;
using gp::transport::ReceiveEvent;

std::unique_ptr<google::protobuf::MessageLite> message_of(proto::PayloadKind kind) {
  switch (kind) {
    case proto::PAYLOAD_TRAJECTORY:
      return std::make_unique<proto::TrajectoryChunk>();
    case proto::PAYLOAD_WEIGHTS:
      return std::make_unique<proto::PolicyWeights>();
    case proto::PAYLOAD_STATUS:
      return std::make_unique<proto::Status>();
    case proto::PAYLOAD_HEARTBEAT:
      return std::make_unique<proto::Heartbeat>();
    default:
      return std::make_unique<proto::Control>();
  }
}

// Every refusal: all events but acceptance and gaps (a gap counts missing
// samples, not this one).
uint64_t dropped(const ReceiveCounters& c) {
  uint64_t n = 0;
  for (int i = 0; i < gp::transport::kReceiveEvents; ++i) {
    const auto e = static_cast<ReceiveEvent>(i);
    if (e != ReceiveEvent::kAccepted && e != ReceiveEvent::kGap) n += c.get(e);
  }
  return n;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gp::fuzz::silence_protobuf_logs();
  FuzzedDataProvider in(data, size);
  const auto kind = static_cast<proto::PayloadKind>(in.ConsumeIntegralInRange<int>(1, 5));
  gp::transport::TransportSettings settings;
  settings.max_chunk_bytes = 4096;  // small limits, so oversize is reachable
  settings.max_weights_bytes = 4096;
  settings.max_message_bytes = 1024;
  ReceiveCounters counters;
  gp::transport::EnvelopeValidator validator(gp::fuzz::kRunId, kind,
                                             settings.max_payload_bytes(kind), counters);
  const auto message = message_of(kind);
  uint64_t envelopes = 0;
  while (in.remaining_bytes() > 0 && envelopes < 16) {
    // Mostly this run's id, sometimes anything.
    const std::string run_id =
        in.ConsumeBool() ? std::string(gp::fuzz::kRunId) : in.ConsumeRandomLengthString(16);
    const std::string sender = in.ConsumeRandomLengthString(16);
    gp::transport::EnvelopeView view;
    view.run_id = run_id;
    view.sender_id = sender;
    view.sequence = in.ConsumeBool() ? in.ConsumeIntegralInRange<uint64_t>(0, 8)
                                     : in.ConsumeIntegral<uint64_t>();
    view.kind = in.ConsumeBool() ? static_cast<int32_t>(kind) : in.ConsumeIntegral<int32_t>();
    view.writer = in.ConsumeIntegralInRange<uint64_t>(0, 3);
    const std::string payload = in.ConsumeRandomLengthString(8192);
    view.payload_size = payload.size();
    message->Clear();
    const bool accepted =
        gp::transport::decode_envelope(validator, counters, view, payload.data(), *message);
    ++envelopes;
    if (accepted && message->ByteSizeLong() > payload.size() * 2 + 64) {
      // A parsed message re-serialises to about its input; far more means
      // the parser invented content.
      std::abort();
    }
  }
  if (counters.get(ReceiveEvent::kAccepted) + dropped(counters) != envelopes) std::abort();
  return 0;
}
