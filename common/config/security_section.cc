// transport.security, when enabled: this process's six files, from dir and
// identity (GRAPHPROX_SECURITY_IDENTITY overrides the identity, and with it
// identity_certificate and private_key) and the explicit fields.
#include "config/sections.h"

#include <filesystem>
#include <string>

#include "config/field_checks.h"

namespace gp {
namespace {

const std::string kPrefix = "transport.security.";

struct Identity {
  std::string name;
  std::string origin;  // " (identity from GRAPHPROX_SECURITY_IDENTITY)", or ""
  bool from_env() const { return !origin.empty(); }
};

Identity security_identity(const proto::SecurityConfig& c, const FieldLocator& loc) {
  const std::string env = transport::identity_from_env();
  const Identity id{env.empty() ? c.identity() : env,
                    env.empty() ? "" : " (identity from GRAPHPROX_SECURITY_IDENTITY)"};
  if (!id.name.empty() && !transport::valid_identity_name(id.name)) {
    loc.fail(kPrefix + "identity", "use 1 to 64 of A-Z a-z 0-9 . _ - (not starting with .), got '" +
                                       id.name + "'" + id.origin);
  }
  return id;
}

struct SecurityFile {
  const char* field;
  bool given;
  const std::string& value;
  std::string& path;
  bool per_identity;  // identities/<identity>/...
};

// A file the config names: relative to the config, and it must exist.
void check_given_file(const SecurityFile& f, const std::string& config_path,
                      const FieldLocator& loc) {
  const std::string field = kPrefix + f.field;
  if (f.value.empty()) loc.fail(field, "empty path");
  f.path = resolve_path(config_path, f.value);
  require_file(loc, field, f.path);
}

// A file taken from dir (and the identity): it must exist.
void check_dir_file(const SecurityFile& f, const proto::SecurityConfig& c, const Identity& id,
                    const std::string& dir, const FieldLocator& loc) {
  const std::string field = kPrefix + f.field;
  if (c.dir().empty()) {
    loc.fail(field, "required when security is enabled (or give transport.security.dir)");
  }
  if (f.per_identity && id.name.empty()) {
    loc.fail(kPrefix + "identity", "required with dir: this process's identity in " + dir +
                                       "/identities (or set GRAPHPROX_SECURITY_IDENTITY)");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(f.path, ec)) {
    loc.fail(field, "no such file '" + f.path + "' (from transport.security.dir" +
                        (f.per_identity ? " and identity '" + id.name + "'" + id.origin : "") +
                        "; deploy/security/make_security.sh makes it)");
  }
}

}  // namespace

transport::SecuritySettings load_security_section(const proto::SecurityConfig& c,
                                                  const std::string& config_path,
                                                  const FieldLocator& loc) {
  const Identity id = security_identity(c, loc);
  const std::string dir = resolve_path(config_path, c.dir());
  if (!c.dir().empty()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      loc.fail(kPrefix + "dir", "no such folder '" + dir + "'");
  }
  transport::SecuritySettings out = transport::security_from_dir(dir, id.name);
  const SecurityFile files[] = {
      {"identity_ca", c.has_identity_ca(), c.identity_ca(), out.identity_ca, false},
      {"identity_certificate", c.has_identity_certificate(), c.identity_certificate(),
       out.identity_certificate, true},
      {"private_key", c.has_private_key(), c.private_key(), out.private_key, true},
      {"permissions_ca", c.has_permissions_ca(), c.permissions_ca(), out.permissions_ca, false},
      {"governance", c.has_governance(), c.governance(), out.governance, false},
      {"permissions", c.has_permissions(), c.permissions(), out.permissions, false},
  };
  for (const SecurityFile& f : files) {
    // The environment's identity replaces the config's, and with it its files.
    if (f.given && !(f.per_identity && id.from_env())) {
      check_given_file(f, config_path, loc);
    } else {
      check_dir_file(f, c, id, dir, loc);
    }
  }
  return out;
}

}  // namespace gp
