// The frame of every GraphProx executable's main(): parse the command line
// (--help and --version exit 0, a usage error exits kExitBadInput), then run
// the program, turning an InputError into "error: ..." on stderr and exit
// kExitBadInput, and any other exception into "internal error: ..." and exit 1.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace gp {

int run_command_line(CLI::App& app, int argc, char** argv, const std::function<int()>& program);

}  // namespace gp
