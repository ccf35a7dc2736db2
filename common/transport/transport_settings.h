#pragma once
// Settings of the DDS transport with their defaults (proto TransportConfig,
// validated by common/config/run_config.cc). No DDS types here, so the
// config loader can fill it without the transport being initialised.

#include <cstdint>
#include <string>

#include "graphprox.pb.h"
#include "transport/security_settings.h"

namespace gp::transport {

namespace proto = ::graphprox::proto;

struct TransportSettings {
  // Cyclone's default port mapping (7400 + 250 * id) fits 16 bits up to 230.
  static constexpr uint32_t kMaxDomainId = 230;

  uint32_t domain_id = 0;
  double max_blocking_time_s = 10.0;  // 1 MB samples need seconds, not the 100 ms default
  double heartbeat_period_s = 1.0;
  uint32_t trajectory_queue = 64;  // keep-all resource limit, writer and reader
  uint32_t heartbeat_queue = 256;  // keep-last depth of a heartbeat reader
  uint64_t max_chunk_bytes = 4ull << 20;
  uint64_t max_weights_bytes = 64ull << 20;
  uint64_t max_message_bytes = 1ull << 20;  // status, heartbeat, control
  SecuritySettings security;                // DDS Security; off by default

  // Largest payload accepted for a kind; 0 for PAYLOAD_UNKNOWN and others.
  uint64_t max_payload_bytes(proto::PayloadKind kind) const;
};

// GRAPHPROX_DDS_DOMAIN, when set, overrides the domain id (so tests and
// parallel runs on one host stay apart). Throws when
// it is not a number in 0..kMaxDomainId (InputError naming the variable).
void apply_domain_override(TransportSettings& settings);

}  // namespace gp::transport
