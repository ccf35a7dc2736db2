#pragma once
// graphprox bench transport: reliable DDS throughput between two processes
// on loopback (this one writes, a copy of graphprox started with the hidden
// --receive flag reads), for chunk-sized and weights-sized samples.

#include <cstdint>
#include <string>

namespace gp::bench {

struct BenchTransportArgs {
  double seconds = 3.0;  // writing time per case
  bool json = false;
  // DDS Security from a deploy/security/make_security.sh folder ("" = off);
  // both processes use `identity` (default GRAPHPROX_SECURITY_IDENTITY).
  std::string security_dir;
  std::string identity;
  // The receiving side (hidden flags; the writer passes them to its child).
  bool receive = false;
  std::string run_id;
  uint32_t domain_id = 0;
};

int run_bench_transport(const BenchTransportArgs& args);

}  // namespace gp::bench
