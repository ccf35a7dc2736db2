#include "transport/topics.h"

#include <stdexcept>

namespace gp::transport {
namespace {

const TopicSpec kSpecs[] = {
    {Topic::kTrajectory, "trajectory", proto::PAYLOAD_TRAJECTORY},
    {Topic::kWeights, "weights", proto::PAYLOAD_WEIGHTS},
    {Topic::kStatus, "status", proto::PAYLOAD_STATUS},
    {Topic::kHeartbeat, "heartbeat", proto::PAYLOAD_HEARTBEAT},
    {Topic::kControl, "control", proto::PAYLOAD_CONTROL},
};

QosPtr new_qos() {
  QosPtr q(dds_create_qos());
  if (!q) throw std::bad_alloc();
  return q;
}

QosPtr common_qos(Topic topic, const TransportSettings& settings, bool writer) {
  QosPtr q = new_qos();
  const auto blocking = static_cast<dds_duration_t>(settings.max_blocking_time_s * 1e9);
  switch (topic) {
    case Topic::kTrajectory: {
      const auto limit = static_cast<int32_t>(settings.trajectory_queue);
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, blocking);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
      dds_qset_resource_limits(q.get(), limit, 1, limit);
      break;
    }
    case Topic::kWeights:
    case Topic::kStatus:
    case Topic::kControl:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, blocking);
      dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
      // The topics are keyless: every writer's samples share one instance,
      // so a reader keeping only the last would let any other writer's
      // sample (a refused one included) replace the learner's before it is
      // taken, and actors waiting for that version would wait for good.
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST,
                       writer || topic == Topic::kStatus ? 1 : kCommandReaderDepth);
      break;
    case Topic::kHeartbeat:
      dds_qset_reliability(q.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q.get(), DDS_DURABILITY_VOLATILE);
      dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST,
                       writer ? 1 : static_cast<int32_t>(settings.heartbeat_queue));
      break;
  }
  return q;
}

}  // namespace

const TopicSpec& topic_spec(Topic topic) { return kSpecs[static_cast<int>(topic)]; }

QosPtr writer_qos(Topic topic, const TransportSettings& settings) {
  return common_qos(topic, settings, true);
}

QosPtr reader_qos(Topic topic, const TransportSettings& settings) {
  return common_qos(topic, settings, false);
}

}  // namespace gp::transport
