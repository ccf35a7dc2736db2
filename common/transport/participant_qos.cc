#include "transport/participant_qos.h"

#include <new>
#include <string>

namespace gp::transport {
namespace {

std::string plugin(const char* name) {
  const std::string dir = security_plugin_dir();
  return dir.empty() ? name : dir + "/lib" + name + ".so";
}

std::string file_uri(const std::string& path) { return "file:" + path; }

}  // namespace

const char* security_plugin_dir() { return GRAPHPROX_DDS_SECURITY_PLUGIN_DIR; }

QosPtr participant_qos(const SecuritySettings& security) {
  if (!security.enabled) return nullptr;
  QosPtr q(dds_create_qos());
  if (!q) throw std::bad_alloc();
  const auto prop = [&](const char* name, const std::string& value) {
    dds_qset_prop(q.get(), name, value.c_str());
  };
  const char* libraries[][3] = {
      {"dds_security_auth", "auth", "authentication"},
      {"dds_security_ac", "access", "access_control"},
      {"dds_security_crypto", "crypto", "crypto"},
  };
  for (const auto& [lib, key, init] : libraries) {
    const std::string prefix = std::string("dds.sec.") + key + ".library.";
    prop((prefix + "path").c_str(), plugin(lib));
    prop((prefix + "init").c_str(), std::string("init_") + init);
    prop((prefix + "finalize").c_str(), std::string("finalize_") + init);
  }
  prop("dds.sec.auth.identity_ca", file_uri(security.identity_ca));
  prop("dds.sec.auth.identity_certificate", file_uri(security.identity_certificate));
  prop("dds.sec.auth.private_key", file_uri(security.private_key));
  prop("dds.sec.access.permissions_ca", file_uri(security.permissions_ca));
  prop("dds.sec.access.governance", file_uri(security.governance));
  prop("dds.sec.access.permissions", file_uri(security.permissions));
  return q;
}

}  // namespace gp::transport
