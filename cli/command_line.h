#pragma once
// The frame of the `graphprox` command line, shared by graphprox and by
// graphprox-bench (which runs `graphprox bench`): the root app with
// --version and --log-level on every subcommand, usage errors as exit
// status 2, and the chosen subcommand's action run with its errors reported.

#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli/commands.h"

namespace gp::cli {

class CommandLine {
 public:
  CommandLine();
  CLI::App& app() { return app_; }
  // Runs `action` when the subcommand `name` (registered on app()) is chosen.
  void add(const std::string& name, Action action);
  // Parses argv, sets up logging and runs the chosen action; the exit status.
  int run(int argc, char** argv);

 private:
  CLI::App app_;
  std::string version_;
  std::string log_level_ = "info";
  std::vector<std::pair<std::string, Action>> actions_;
};

}  // namespace gp::cli
