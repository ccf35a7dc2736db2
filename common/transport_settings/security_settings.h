#pragma once
// The DDS Security files of one process (proto SecurityConfig, resolved by
// common/config/security_section.cc or a --security flag). No DDS types here;
// transport/participant_qos.h turns them into Cyclone's dds.sec.* properties.

#include <string>

namespace gp::transport {

struct SecuritySettings {
  bool enabled = false;
  std::string identity;  // the identity's name, for logs (may be empty with explicit files)
  // Paths of existing files; every one is set when enabled.
  std::string identity_ca;
  std::string identity_certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

// GRAPHPROX_SECURITY_IDENTITY, or "" when unset or empty.
std::string identity_from_env();

// True for names make_security.sh issues: 1 to 64 of A-Z a-z 0-9 . _ -, not
// starting with a dot.
bool valid_identity_name(const std::string& name);

// The files of `identity` in a folder made by deploy/security/make_security.sh
// (dir/ca.pem as both CAs, governance.p7s, permissions.p7s,
// identities/<identity>/cert.pem and key.pem). Checks nothing.
SecuritySettings security_from_dir(const std::string& dir, const std::string& identity);

// The first of the six files that is not a readable regular file, as
// "field 'path'", or "" when all are. For callers that have no config line
// to point at (flags).
std::string first_missing_file(const SecuritySettings& s);

}  // namespace gp::transport
