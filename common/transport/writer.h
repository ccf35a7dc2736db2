#pragma once
// Typed writers of the wire messages: serialise, wrap in an Envelope (run id,
// sender id, sequence number, kind) and write with the topic's QoS. Reliable
// writes block up to transport.max_blocking_time_s when the keep-all queue is
// full (back-pressure) and then throw TransportError with code
// DDS_RETCODE_TIMEOUT. Thread-safe.

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "transport/node_core.h"
#include "transport/topics.h"
#include "wire.pb.h"

namespace gp::transport {

// Every envelope field as given: for tests and tools that must send what a
// well-behaved writer never would (wrong run id, unknown kind, gaps).
struct RawEnvelope {
  std::string run_id;
  std::string sender_id;
  uint64_t sequence = 0;
  int32_t kind = 0;
  std::string payload;
  std::string auth_tag;
};

class EnvelopeWriter {
 public:
  EnvelopeWriter(std::shared_ptr<NodeCore> core, Topic topic);
  EnvelopeWriter(EnvelopeWriter&&) = default;
  EnvelopeWriter& operator=(EnvelopeWriter&&) = default;

  // Writes one serialised payload of this topic's kind with the next sequence
  // number. Throws TransportError: payload above the kind's limit
  // (BAD_PARAMETER), node shut down (ALREADY_DELETED), full queue for
  // max_blocking_time (TIMEOUT), or any other DDS failure.
  void write_payload(std::string_view payload);
  void write_raw(const RawEnvelope& envelope);

  // Readers matched now (0 once the node is shut down).
  uint32_t matched_readers() const;
  // Waits until at least `readers` readers match (discovery done). False on timeout.
  bool wait_for_readers(uint32_t readers, double timeout_s) const;
  // Waits until every matched reliable reader acknowledged everything written.
  bool wait_for_acks(double timeout_s) const;

  Topic topic() const { return topic_; }
  uint64_t samples_written() const { return written_->load(std::memory_order_relaxed); }

 private:
  void write_envelope(const std::string& run_id, const std::string& sender_id, uint64_t sequence,
                      int32_t kind, std::string_view payload, std::string_view auth_tag);
  NodeCore& core() const { return writer_.core(); }

  Topic topic_;
  OwnedEntity writer_;
  std::unique_ptr<std::atomic<uint64_t>> next_sequence_;
  std::unique_ptr<std::atomic<uint64_t>> written_;
};

template <class Msg>
class Writer : public EnvelopeWriter {
 public:
  explicit Writer(std::shared_ptr<NodeCore> core)
      : EnvelopeWriter(std::move(core), topic_of<Msg>()) {}

  void write(const Msg& message) {
    std::string bytes;
    if (!message.SerializeToString(&bytes)) {
      throw std::runtime_error("cannot serialise " + message.GetTypeName());
    }
    write_payload(bytes);
  }
};

using TrajectoryWriter = Writer<proto::TrajectoryChunk>;
using WeightsWriter = Writer<proto::PolicyWeights>;
using StatusWriter = Writer<proto::Status>;
using HeartbeatWriter = Writer<proto::Heartbeat>;
using ControlWriter = Writer<proto::Control>;

}  // namespace gp::transport
