#pragma once
// The run config the model and learner benchmarks use without --config: the
// paper's 40x40/30 setting, from the working folder or the source tree.

#include <filesystem>
#include <string>

#ifndef GRAPHPROX_SOURCE_DIR
#define GRAPHPROX_SOURCE_DIR "."
#endif

namespace gp::bench {

inline std::string default_bench_config() {
  const std::string local = "configs/warehouse40-30.textproto";
  if (std::filesystem::exists(local)) return local;
  return std::string(GRAPHPROX_SOURCE_DIR) + "/" + local;
}

}  // namespace gp::bench
