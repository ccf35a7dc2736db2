#pragma once
// What a figure was measured on, for run summaries and results pages.

#include <string>

namespace gp {

// "<cpu model>, <n> cores, <memory> GiB" from /proc (Linux); parts that
// cannot be read are left out.
std::string machine_description();

// The current time, UTC, as 2026-12-15T03:20:00Z.
std::string utc_timestamp();

// This host's name (gethostname); "unknown" when it cannot be read.
std::string host_name();

}  // namespace gp
