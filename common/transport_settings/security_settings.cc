#include "transport_settings/security_settings.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <utility>

namespace gp::transport {

std::string identity_from_env() {
  const char* env = std::getenv("GRAPHPROX_SECURITY_IDENTITY");
  return env == nullptr ? "" : env;
}

bool valid_identity_name(const std::string& name) {
  static const std::regex kName("[A-Za-z0-9_-][A-Za-z0-9._-]{0,63}");
  return std::regex_match(name, kName);
}

SecuritySettings security_from_dir(const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  const fs::path d(dir);
  const fs::path id = d / "identities" / identity;
  SecuritySettings s;
  s.enabled = true;
  s.identity = identity;
  s.identity_ca = (d / "ca.pem").string();
  s.identity_certificate = (id / "cert.pem").string();
  s.private_key = (id / "key.pem").string();
  s.permissions_ca = (d / "ca.pem").string();
  s.governance = (d / "governance.p7s").string();
  s.permissions = (d / "permissions.p7s").string();
  return s;
}

std::string first_missing_file(const SecuritySettings& s) {
  const std::pair<const char*, const std::string*> files[] = {
      {"identity_ca", &s.identity_ca}, {"identity_certificate", &s.identity_certificate},
      {"private_key", &s.private_key}, {"permissions_ca", &s.permissions_ca},
      {"governance", &s.governance},   {"permissions", &s.permissions}};
  for (const auto& [field, path] : files) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*path, ec) || access(path->c_str(), R_OK) != 0) {
      return std::string(field) + " '" + *path + "'";
    }
  }
  return "";
}

}  // namespace gp::transport
