#pragma once
// Elapsed wall time for rates, timeouts and reports, on the steady clock (it
// never goes backwards).

#include <chrono>

namespace gp {

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace gp
