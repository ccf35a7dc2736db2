#pragma once
// One place that configures spdlog for every GraphProx binary: logs go to
// stderr (stdout is kept for tables and JSON), with the process name.

#include <string>

namespace gp {

// level: trace, debug, info, warn, error, off. Throws InputError("--log-level")
// for anything else.
void setup_logging(const std::string& process_name, const std::string& level);

}  // namespace gp
