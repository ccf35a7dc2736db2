#pragma once
// One place that configures spdlog for every GraphProx binary: logs go to
// stderr (stdout is kept for tables and JSON), with the process name.

#include <string>

namespace gp {

// level: trace, debug, info, warn, error, off. Throws InputError("--log-level")
// for anything else. Levels are coloured on a terminal unless NO_COLOR is set.
void setup_logging(const std::string& process_name, const std::string& level);

// True when the environment asks for no colour: NO_COLOR set to any
// non-empty value (https://no-color.org). Everything that prints colour asks.
bool no_color();

}  // namespace gp
