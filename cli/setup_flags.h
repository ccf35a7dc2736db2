#pragma once
// The flags that say which instances a command runs on — --config F, or
// --map F [--scen F] --agents N — plus the episode and planner limits, shared
// by eval, plan and render.

#include <CLI/CLI.hpp>
#include <string>

#include "config/run_config.h"
#include "eval/controller.h"

namespace gp::cli {

struct SetupFlags {
  std::string config, map, scen;
  int agents = 0;
  int max_steps = 0;
  double time_limit_s = 0.0;
};

void add_setup_flags(CLI::App& cmd, SetupFlags& flags);

// The setup the flags describe; InputError naming the flag or file otherwise.
RunSetup make_setup(const SetupFlags& flags, const CLI::App& cmd);

// Method settings from the config's `planners` section and --time-limit.
MethodOptions method_options(const RunSetup& setup, const SetupFlags& flags, const CLI::App& cmd);

}  // namespace gp::cli
