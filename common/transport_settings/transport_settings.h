#pragma once
// Settings of the DDS transport with their defaults (proto TransportConfig,
// validated by common/config/transport_section.cc). No DDS types here and no
// link to Cyclone, so the config loader (and all that uses it: eval, plan,
// render) fills it without the transport.

#include <cstdint>
#include <string>

#include "config.pb.h"
#include "transport_settings/security_settings.h"
#include "wire.pb.h"

namespace gp::transport {

namespace proto = ::graphprox::proto;

struct TransportSettings {
  // Cyclone's default port mapping (7400 + 250 * id) fits 16 bits up to 230.
  static constexpr uint32_t kMaxDomainId = 230;

  uint32_t domain_id = 0;
  // The DDS partition every entity of a node joins; empty means the run's
  // own, "graphprox.<run id>" (default_partition). `graphprox train` gives
  // each local run one of its own (GRAPHPROX_DDS_PARTITION).
  std::string partition;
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

// "graphprox.<run id>": the partition of a run whose processes were started
// separately (several hosts, systemd, by hand).
std::string default_partition(const std::string& run_id);

// The partition `settings` put a node of `run_id` in.
std::string partition_of(const std::string& run_id, const TransportSettings& settings);

// Environment overrides, so tests and parallel runs on one host stay apart:
// GRAPHPROX_DDS_DOMAIN (a number in 0..kMaxDomainId) replaces the domain id,
// GRAPHPROX_DDS_PARTITION (1 to 128 characters without * ? \) the
// partition. Throws InputError naming the variable for a bad value.
void apply_environment_overrides(TransportSettings& settings);

}  // namespace gp::transport
