#include "transport/writer.h"

#include <chrono>
#include <thread>

#include "envelope.h"
#include "transport/dds_error.h"

namespace gp::transport {
namespace {

dds_sequence_octet octets(std::string_view bytes) {
  dds_sequence_octet s;
  s._maximum = static_cast<uint32_t>(bytes.size());
  s._length = static_cast<uint32_t>(bytes.size());
  // dds_write only reads the sample; _release = false keeps Cyclone's hands off.
  s._buffer = const_cast<uint8_t*>(reinterpret_cast<const uint8_t*>(bytes.data()));
  s._release = false;
  return s;
}

dds_duration_t duration(double seconds) {
  return static_cast<dds_duration_t>(std::max(0.0, seconds) * 1e9);
}

}  // namespace

EnvelopeWriter::EnvelopeWriter(std::shared_ptr<NodeCore> core, Topic topic)
    : topic_(topic),
      next_sequence_(std::make_unique<std::atomic<uint64_t>>(1)),
      written_(std::make_unique<std::atomic<uint64_t>>(0)) {
  if (core->closed())
    throw TransportError("create writer: node shut down", DDS_RETCODE_ALREADY_DELETED);
  const QosPtr qos = writer_qos(topic, core->settings);
  const dds_entity_t w =
      check_dds(dds_create_writer(core->publisher, core->topic(topic), qos.get(), nullptr),
                "dds_create_writer");
  writer_ = OwnedEntity(std::move(core), w);
}

void EnvelopeWriter::write_payload(std::string_view payload) {
  const TopicSpec& spec = topic_spec(topic_);
  const uint64_t limit = core().settings.max_payload_bytes(spec.kind);
  if (payload.size() > limit) {
    throw TransportError(std::string("write ") + spec.name + ": payload of " +
                             std::to_string(payload.size()) + " bytes above the limit of " +
                             std::to_string(limit),
                         DDS_RETCODE_BAD_PARAMETER);
  }
  const uint64_t sequence = next_sequence_->fetch_add(1, std::memory_order_relaxed);
  write_envelope(core().run_id, core().sender_id, sequence, spec.kind, payload, {});
}

void EnvelopeWriter::write_raw(const RawEnvelope& e) {
  write_envelope(e.run_id, e.sender_id, e.sequence, e.kind, e.payload, e.auth_tag);
}

void EnvelopeWriter::write_envelope(const std::string& run_id, const std::string& sender_id,
                                    uint64_t sequence, int32_t kind, std::string_view payload,
                                    std::string_view auth_tag) {
  if (core().closed()) {
    throw TransportError(std::string("write ") + topic_spec(topic_).name + ": node shut down",
                         DDS_RETCODE_ALREADY_DELETED);
  }
  if (payload.size() > UINT32_MAX || auth_tag.size() > UINT32_MAX) {
    throw TransportError("write: payload above 4 GiB", DDS_RETCODE_BAD_PARAMETER);
  }
  graphprox_wire_Envelope sample;
  sample.run_id = const_cast<char*>(run_id.c_str());
  sample.sender_id = const_cast<char*>(sender_id.c_str());
  sample.sequence_number = sequence;
  sample.kind = kind;
  sample.payload = octets(payload);
  sample.auth_tag = octets(auth_tag);
  const dds_return_t ret = dds_write(writer_.get(), &sample);
  if (ret < 0) {
    throw TransportError(std::string("dds_write (") + topic_spec(topic_).name + ")", ret);
  }
  written_->fetch_add(1, std::memory_order_relaxed);
}

uint32_t EnvelopeWriter::matched_readers() const {
  if (core().closed()) return 0;
  dds_publication_matched_status_t status;
  check_dds(dds_get_publication_matched_status(writer_.get(), &status),
            "dds_get_publication_matched_status");
  return status.current_count;
}

bool EnvelopeWriter::wait_for_readers(uint32_t readers, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (core().closed()) return false;
    if (matched_readers() >= readers) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool EnvelopeWriter::wait_for_acks(double timeout_s) const {
  if (core().closed()) return false;
  const dds_return_t ret = dds_wait_for_acks(writer_.get(), duration(timeout_s));
  if (ret == DDS_RETCODE_TIMEOUT) return false;
  check_dds(ret, "dds_wait_for_acks");
  return true;
}

}  // namespace gp::transport
