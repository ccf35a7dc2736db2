#pragma once
// Names of a test process's own for what parallel test processes must not
// share: the DDS domain and the run id (the DDS partition follows it).

#include <unistd.h>

#include <cstdint>
#include <string>

namespace gp::test {

// A DDS domain of this test process's own, in 20 .. 219 (ctest runs test
// processes in parallel; domains below 20 are left to users).
inline uint32_t test_domain() { return 20 + static_cast<uint32_t>(getpid() % 200); }

// A run id of this test process's own.
inline std::string test_run_id(const std::string& prefix) {
  return prefix + "-" + std::to_string(getpid());
}

}  // namespace gp::test
