#include "transport/node_core.h"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "envelope.h"
#include "transport/dds_error.h"
#include "transport/participant_qos.h"

namespace gp::transport {
namespace {

// A partition name must not contain the wildcards * and ?.
void check_name(const std::string& what, const std::string& s) {
  if (s.empty() || s.size() > 128 || s.find_first_of("*?\\") != std::string::npos) {
    throw std::invalid_argument(what + ": need 1 to 128 characters without * ? \\, got '" + s +
                                "'");
  }
}

}  // namespace

NodeCore::NodeCore(std::string run_id_in, std::string sender_id_in,
                   const TransportSettings& settings_in)
    : run_id(std::move(run_id_in)),
      sender_id(std::move(sender_id_in)),
      partition(partition_of(run_id, settings_in)),
      settings(settings_in) {
  check_name("run id", run_id);
  check_name("sender id", sender_id);
  check_name("partition", partition);
  if (settings.domain_id > TransportSettings::kMaxDomainId) {
    throw std::invalid_argument("domain id " + std::to_string(settings.domain_id) + " above " +
                                std::to_string(TransportSettings::kMaxDomainId));
  }
  domain = std::make_unique<DomainRef>(settings.domain_id);
  try {
    const QosPtr participant_qos_or_null = participant_qos(settings.security);
    participant =
        dds_create_participant(settings.domain_id, participant_qos_or_null.get(), nullptr);
    if (participant < 0 && settings.security.enabled) {
      // Cyclone logs the plugin's reason (bad certificate, unsigned document, ...) itself.
      throw TransportError("dds_create_participant with DDS Security (certificate " +
                               settings.security.identity_certificate + ", permissions " +
                               settings.security.permissions + ")",
                           participant);
    }
    check_dds(participant, "dds_create_participant");
    QosPtr qos(dds_create_qos());
    const char* parts[] = {partition.c_str()};
    dds_qset_partition(qos.get(), 1, parts);
    publisher =
        check_dds(dds_create_publisher(participant, qos.get(), nullptr), "dds_create_publisher");
    subscriber =
        check_dds(dds_create_subscriber(participant, qos.get(), nullptr), "dds_create_subscriber");
    for (int i = 0; i < 5; ++i) {
      const TopicSpec& spec = topic_spec(static_cast<Topic>(i));
      topics[i] = check_dds(
          dds_create_topic(participant, &graphprox_wire_Envelope_desc, spec.name, nullptr, nullptr),
          "dds_create_topic");
    }
  } catch (...) {
    shutdown();
    throw;
  }
  spdlog::debug("dds: node '{}' on domain {}, partition {}", sender_id, settings.domain_id,
                partition);
  if (settings.security.enabled) {
    spdlog::info("dds: node '{}' with DDS Security on (certificate {})", sender_id,
                 settings.security.identity_certificate);
  }
}

void NodeCore::shutdown() {
  std::lock_guard<std::mutex> lock(shutdown_mutex_);
  if (closed_.exchange(true, std::memory_order_acq_rel)) return;
  if (participant > 0) {
    const dds_return_t ret = dds_delete(participant);
    if (ret < 0) spdlog::warn("{}", dds_error_text("dds_delete (participant)", ret));
  }
  // Handles stay as they were: a writer or reader still holding one gets
  // "already deleted" from Cyclone, and checks closed() first anyway.
  domain.reset();
}

void OwnedEntity::reset() {
  if (entity_ > 0 && core_ && !core_->closed()) {
    const dds_return_t ret = dds_delete(entity_);
    if (ret < 0) spdlog::debug("{}", dds_error_text("dds_delete", ret));
  }
  entity_ = 0;
  core_.reset();
}

}  // namespace gp::transport
