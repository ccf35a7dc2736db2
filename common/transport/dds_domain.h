#pragma once
// The Cyclone domain a process joins. Without CYCLONEDDS_URI the domain is
// created with the built-in loopback-only config below, so a local run never
// sends discovery traffic on a real network card; with CYCLONEDDS_URI set,
// Cyclone reads that config instead (deploy/cyclonedds/).

#include <dds/dds.h>

#include <cstdint>
#include <string>

namespace gp::transport {

// deploy/cyclonedds/loopback.xml as a string: interface lo, multicast off,
// unicast discovery to 127.0.0.1, participant index auto (up to 64
// processes), 65500 B messages and 65000 B fragments for throughput.
const std::string& loopback_config_xml();

// True when the user points Cyclone at a config file (CYCLONEDDS_URI set and
// not empty).
bool user_config_given();

// One reference to a domain this process joined; the last reference
// deletes a domain created here. Processes normally hold one, but tests may
// run several nodes on one domain in one process.
class DomainRef {
 public:
  // Creates (or shares) the domain: the loopback config unless
  // user_config_given(), in which case Cyclone creates it from
  // CYCLONEDDS_URI with the participant.
  explicit DomainRef(uint32_t domain_id);
  ~DomainRef();
  DomainRef(const DomainRef&) = delete;
  DomainRef& operator=(const DomainRef&) = delete;

  uint32_t id() const { return id_; }

 private:
  uint32_t id_;
};

}  // namespace gp::transport
