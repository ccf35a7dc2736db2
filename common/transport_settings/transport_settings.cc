#include "transport_settings/transport_settings.h"

#include <cstdlib>

#include "util/input_error.h"

namespace gp::transport {

uint64_t TransportSettings::max_payload_bytes(proto::PayloadKind kind) const {
  switch (kind) {
    case proto::PAYLOAD_TRAJECTORY:
      return max_chunk_bytes;
    case proto::PAYLOAD_WEIGHTS:
      return max_weights_bytes;
    case proto::PAYLOAD_STATUS:
    case proto::PAYLOAD_HEARTBEAT:
    case proto::PAYLOAD_CONTROL:
      return max_message_bytes;
    default:
      return 0;
  }
}

std::string default_partition(const std::string& run_id) { return "graphprox." + run_id; }

std::string partition_of(const std::string& run_id, const TransportSettings& settings) {
  return settings.partition.empty() ? default_partition(run_id) : settings.partition;
}

void apply_environment_overrides(TransportSettings& settings) {
  if (const char* part = std::getenv("GRAPHPROX_DDS_PARTITION"); part && *part) {
    const std::string p = part;
    if (p.size() > 128 || p.find_first_of("*?\\") != std::string::npos) {
      throw InputError("GRAPHPROX_DDS_PARTITION", 0,
                       "must be 1 to 128 characters without * ? \\, got '" + p + "'");
    }
    settings.partition = p;
  }
  const char* env = std::getenv("GRAPHPROX_DDS_DOMAIN");
  if (env == nullptr || *env == '\0') return;
  char* end = nullptr;
  const unsigned long id = std::strtoul(env, &end, 10);
  if (*end != '\0' || id > TransportSettings::kMaxDomainId) {
    throw InputError("GRAPHPROX_DDS_DOMAIN", 0,
                     "must be a number in 0.." + std::to_string(TransportSettings::kMaxDomainId) +
                         ", got '" + env + "'");
  }
  settings.domain_id = static_cast<uint32_t>(id);
}

}  // namespace gp::transport
