#pragma once
// The five GraphProx topics, what each carries and its QoS (docs/design.md,
// "Topics and QoS"). Every topic's sample type is the Envelope of
// proto/envelope.idl; the payload kind says which Protobuf message is inside.

#include <dds/dds.h>

#include <memory>
#include <type_traits>

#include "transport_settings/transport_settings.h"
#include "wire.pb.h"

namespace gp::transport {

enum class Topic { kTrajectory, kWeights, kStatus, kHeartbeat, kControl };

struct TopicSpec {
  Topic topic;
  const char* name;  // the DDS topic name; the run id's partition scopes it
  proto::PayloadKind kind;
};

const TopicSpec& topic_spec(Topic topic);

// Which topic a wire message travels on.
template <class Msg>
constexpr Topic topic_of() {
  if constexpr (std::is_same_v<Msg, proto::TrajectoryChunk>) {
    return Topic::kTrajectory;
  } else if constexpr (std::is_same_v<Msg, proto::PolicyWeights>) {
    return Topic::kWeights;
  } else if constexpr (std::is_same_v<Msg, proto::Status>) {
    return Topic::kStatus;
  } else if constexpr (std::is_same_v<Msg, proto::Heartbeat>) {
    return Topic::kHeartbeat;
  } else {
    static_assert(std::is_same_v<Msg, proto::Control>, "not a wire message");
    return Topic::kControl;
  }
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Writer and reader QoS of a topic:
//   trajectory  reliable, keep-all, volatile; trajectory_queue samples at most
//               (a full writer blocks up to max_blocking_time: back-pressure)
//   weights     reliable, transient-local, keep-last 1 per writer (late joiners
//               get the newest), kCommandReaderDepth per reader
//   status      reliable, transient-local, keep-last 1
//   heartbeat   best-effort, keep-last 1 per writer, heartbeat_queue per reader
//   control     reliable, transient-local, keep-last 1 per writer (a late actor
//               still sees stop), kCommandReaderDepth per reader
inline constexpr int32_t kCommandReaderDepth = 8;
QosPtr writer_qos(Topic topic, const TransportSettings& settings);
QosPtr reader_qos(Topic topic, const TransportSettings& settings);

}  // namespace gp::transport
