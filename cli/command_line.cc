#include "cli/command_line.h"

#include "util/command_main.h"
#include "util/input_error.h"
#include "util/logging.h"
#include "util/version.h"

#ifdef GRAPHPROX_WITH_TORCH
#include "model/torch_runtime.h"
#endif

namespace gp::cli {
namespace {

const char* const kLogLevelHelp = "trace, debug, info, warn, error, off (default info)";

// --log-level and --version on every subcommand too, so that they work after
// its name (`graphprox eval --log-level warn ...`) and show in its --help.
void add_common_flags(CLI::App& app, std::string& log_level, const std::string& version) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    sub->set_version_flag("--version", version);
    sub->add_option("--log-level", log_level, kLogLevelHelp);
    add_common_flags(*sub, log_level, version);
  }
}

}  // namespace

CommandLine::CommandLine()
    : app_("GraphProx: graph reinforcement learning for warehouse robot fleets"),
      version_(std::string("graphprox ") + gp::kVersion) {
  app_.set_version_flag("--version", version_);
  app_.require_subcommand(1);
  app_.add_option("--log-level", log_level_, kLogLevelHelp);
}

void CommandLine::add(const std::string& name, Action action) {
  actions_.emplace_back(name, std::move(action));
}

int CommandLine::run(int argc, char** argv) {
  add_common_flags(app_, log_level_, version_);
  return run_command_line(app_, argc, argv, [this] {
    setup_logging("graphprox", log_level_);
#ifdef GRAPHPROX_WITH_TORCH
    configure_torch_runtime();
#endif
    for (const auto& [name, action] : actions_)
      if (app_.got_subcommand(name)) return action();
    return kExitBadInput;  // require_subcommand(1) makes this unreachable
  });
}

}  // namespace gp::cli
