#pragma once
// The QoS of a GraphProx participant: with security enabled, the dds.sec.*
// properties that make Cyclone load its builtin DDS Security plugins
// (authentication, access control, cryptography) with this process's files.
// Properties on the participant work both with the built-in loopback config
// and with a CYCLONEDDS_URI config (which must then not carry a <Security>
// element of its own).

#include "transport/topics.h"
#include "transport_settings/security_settings.h"

namespace gp::transport {

// A participant QoS; nullptr when security is off (Cyclone's defaults, as
// before security existed).
QosPtr participant_qos(const SecuritySettings& security);

// Where Cyclone's security plugins are (found by CMake next to Debian's
// libddsc), or "" to let Cyclone search its default library path.
const char* security_plugin_dir();

}  // namespace gp::transport
