#pragma once
// What the service benchmarks share: the run config they use without
// --config (the paper's 40x40/30 setting, from the working folder or the
// source tree), its transport settings as this host's environment overrides
// them, and how long they wait for another process.

#include <filesystem>
#include <string>

#include "config/run_config.h"
#include "transport_settings/transport_settings.h"

#ifndef GRAPHPROX_SOURCE_DIR
#define GRAPHPROX_SOURCE_DIR "."
#endif

namespace gp::bench {

// Seconds a benchmark waits for a child, a reader or an acknowledgement.
constexpr double kTimeout = 60.0;

inline std::string default_bench_config() {
  const std::string local = "configs/warehouse40-30.textproto";
  if (std::filesystem::exists(local)) return local;
  return std::string(GRAPHPROX_SOURCE_DIR) + "/" + local;
}

struct BenchSetup {
  RunSetup run;
  // run.transport with GRAPHPROX_DDS_DOMAIN and GRAPHPROX_DDS_PARTITION applied.
  transport::TransportSettings transport;
};

// Loads `config`, first set to the default when empty.
inline BenchSetup load_bench_setup(std::string& config) {
  if (config.empty()) config = default_bench_config();
  BenchSetup b{load_run_config(config), {}};
  b.transport = b.run.transport;
  transport::apply_environment_overrides(b.transport);
  return b;
}

}  // namespace gp::bench
