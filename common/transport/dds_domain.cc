#include "transport/dds_domain.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <map>
#include <mutex>

#include "transport/dds_error.h"

namespace gp::transport {
namespace {

struct DomainEntry {
  dds_entity_t entity = 0;  // 0 when Cyclone owns the domain (CYCLONEDDS_URI)
  int references = 0;
};

// Counted under one mutex so a domain is never created while its previous
// incarnation is still being deleted.
std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

std::map<uint32_t, DomainEntry>& registry() {
  static std::map<uint32_t, DomainEntry> r;
  return r;
}

}  // namespace

const std::string& loopback_config_xml() {
  static const std::string xml =
      "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\">"
      "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      "<AllowMulticast>false</AllowMulticast>"
      "<MaxMessageSize>65500B</MaxMessageSize><FragmentSize>65000B</FragmentSize></General>"
      "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>"
      "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
      "</Domain></CycloneDDS>";
  return xml;
}

bool user_config_given() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && *uri != '\0';
}

DomainRef::DomainRef(uint32_t domain_id) : id_(domain_id) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  DomainEntry& entry = registry()[domain_id];
  if (entry.references == 0) {
    if (user_config_given()) {
      spdlog::info("dds: domain {} from CYCLONEDDS_URI={}", domain_id,
                   std::getenv("CYCLONEDDS_URI"));
      entry.entity = 0;
    } else {
      entry.entity = check_dds(dds_create_domain(domain_id, loopback_config_xml().c_str()),
                               "dds_create_domain (loopback config)");
      spdlog::debug("dds: domain {} on loopback", domain_id);
    }
  }
  ++entry.references;
}

DomainRef::~DomainRef() {
  std::lock_guard<std::mutex> lock(registry_mutex());
  auto it = registry().find(id_);
  if (it == registry().end() || --it->second.references > 0) return;
  const dds_entity_t entity = it->second.entity;
  registry().erase(it);
  if (entity == 0) return;
  const dds_return_t ret = dds_delete(entity);
  if (ret < 0) spdlog::warn("{}", dds_error_text("dds_delete (domain)", ret));
}

}  // namespace gp::transport
