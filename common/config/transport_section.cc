// The transport section: DDS domain, blocking time, heartbeat period, queue
// depths and payload limits (transport_settings/transport_settings.h).
#include "config/sections.h"

#include <string>

#include "config/field_checks.h"

namespace gp {

void load_transport_section(RunSetup& s, const FieldLocator& loc) {
  const proto::TransportConfig& t = s.config.transport();
  transport::TransportSettings& out = s.transport;
  const std::string p = "transport.";
  if (t.has_domain_id()) {
    out.domain_id = checked_uint(loc, p + "domain_id", t.domain_id());
  }
  if (t.has_max_blocking_time_s()) {
    out.max_blocking_time_s =
        checked_seconds(loc, p + "max_blocking_time_s", t.max_blocking_time_s(), 0.001, 3600.0);
  }
  if (t.has_heartbeat_period_s()) {
    out.heartbeat_period_s =
        checked_seconds(loc, p + "heartbeat_period_s", t.heartbeat_period_s(), 0.01, 3600.0);
  }
  if (t.has_trajectory_queue()) {
    out.trajectory_queue = checked_uint(loc, p + "trajectory_queue", t.trajectory_queue());
  }
  if (t.has_heartbeat_queue()) {
    out.heartbeat_queue = checked_uint(loc, p + "heartbeat_queue", t.heartbeat_queue());
  }
  if (t.has_max_chunk_bytes())
    out.max_chunk_bytes = checked_uint(loc, p + "max_chunk_bytes", t.max_chunk_bytes());
  if (t.has_max_weights_bytes())
    out.max_weights_bytes = checked_uint(loc, p + "max_weights_bytes", t.max_weights_bytes());
  if (t.has_max_message_bytes())
    out.max_message_bytes = checked_uint(loc, p + "max_message_bytes", t.max_message_bytes());
  if (t.security().enabled())
    out.security = load_security_section(t.security(), s.config_path, loc);
}

}  // namespace gp
