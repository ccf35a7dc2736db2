#pragma once
// Typed readers of the wire messages. take() waits (on a DDS waitset, never
// longer than the timeout) for the next sample that passes the receive
// checks (envelope_validator.h) and parses; every sample taken is counted by
// what happened to it (receive_counters.h) and its loan returned at once.
// One thread per reader; counters() may be read from any thread.

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "transport/envelope_validator.h"
#include "transport/node_core.h"
#include "transport/receive_counters.h"
#include "transport/topics.h"
#include "wire.pb.h"

namespace google::protobuf {
class MessageLite;
}

namespace gp::transport {

struct SampleInfo {
  std::string sender_id;
  uint64_t sequence = 0;
};

template <class Msg>
struct Received {
  Msg message;
  SampleInfo info;
};

class EnvelopeReader {
 public:
  EnvelopeReader(std::shared_ptr<NodeCore> core, Topic topic);
  EnvelopeReader(EnvelopeReader&&) = default;
  EnvelopeReader& operator=(EnvelopeReader&&) = default;

  // Waits until at least `writers` writers match. False on timeout or shutdown.
  bool wait_for_writers(uint32_t writers, double timeout_s) const;

  std::map<std::string, uint64_t> counters() const { return counters_->snapshot(); }
  const ReceiveCounters& counter_values() const { return *counters_; }
  Topic topic() const { return topic_; }

 protected:
  // Parses the next accepted sample into `out`, waiting up to timeout_s
  // (0 = only what is already there). False on timeout or once the node is
  // shut down.
  bool take_into(google::protobuf::MessageLite& out, SampleInfo& info, double timeout_s);

 private:
  enum class Outcome { kNone, kRejected, kAccepted };
  Outcome take_one(google::protobuf::MessageLite& out, SampleInfo& info);
  NodeCore& core() const { return reader_.core(); }

  Topic topic_;
  std::shared_ptr<ReceiveCounters> counters_;
  std::unique_ptr<EnvelopeValidator> validator_;
  OwnedEntity reader_;
  OwnedEntity waitset_;
  OwnedEntity condition_;
};

template <class Msg>
class Reader : public EnvelopeReader {
 public:
  explicit Reader(std::shared_ptr<NodeCore> core)
      : EnvelopeReader(std::move(core), topic_of<Msg>()) {}

  std::optional<Received<Msg>> take(double timeout_s) {
    Received<Msg> r;
    if (!take_into(r.message, r.info, timeout_s)) return std::nullopt;
    return r;
  }

  // Up to `max` samples: waits up to timeout_s for the first, then takes only
  // what is already there.
  std::vector<Received<Msg>> take_all(size_t max, double timeout_s) {
    std::vector<Received<Msg>> out;
    while (out.size() < max) {
      auto r = take(out.empty() ? timeout_s : 0.0);
      if (!r) break;
      out.push_back(std::move(*r));
    }
    return out;
  }
};

using TrajectoryReader = Reader<proto::TrajectoryChunk>;
using WeightsReader = Reader<proto::PolicyWeights>;
using StatusReader = Reader<proto::Status>;
using HeartbeatReader = Reader<proto::Heartbeat>;
using ControlReader = Reader<proto::Control>;

}  // namespace gp::transport
