// graphprox: the user's command line.

#include <spdlog/spdlog.h>

#include <iostream>

#include "cli/commands.h"
#include "util/input_error.h"
#include "util/logging.h"
#include "util/version.h"

#ifdef GRAPHPROX_WITH_TORCH
#include "model/torch_runtime.h"
#endif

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

int main(int argc, char** argv) {
  CLI::App app{"GraphProx: graph reinforcement learning for warehouse robot fleets"};
  const std::string version = std::string("graphprox ") + gp::kVersion;
  app.set_version_flag("--version", version);
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, kLogLevelHelp);
  const gp::cli::Action eval = gp::cli::add_eval_command(app);
  const gp::cli::Action plan = gp::cli::add_plan_command(app);
  const gp::cli::Action render = gp::cli::add_render_command(app);
  const gp::cli::Action bench = gp::cli::add_bench_command(app);
  const gp::cli::Action train = gp::cli::add_train_command(app);
  const gp::cli::Action monitor = gp::cli::add_monitor_command(app);
  const gp::cli::Action package = gp::cli::add_package_command(app);
  const gp::cli::Action plot = gp::cli::add_plot_command(app);
  const gp::cli::Action check = gp::cli::add_check_command(app);
  std::string command_line = "graphprox";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    // Quoted the way a shell reads it back (for the report's header).
    if (a.find_first_of(" \t'\"()$;&|<>*?`\\") == std::string::npos) {
      command_line += " " + a;
    } else if (a.find('\'') == std::string::npos) {
      command_line += " '" + a + "'";
    } else {
      std::string q;
      for (char c : a)
        q += std::string(c == '"' || c == '$' || c == '`' || c == '\\' ? "\\" : "") + c;
      command_line += " \"" + q + "\"";
    }
  }
  const gp::cli::Action report = gp::cli::add_report_command(app, command_line);
#ifdef GRAPHPROX_WITH_TORCH
  const gp::cli::Action export_policy = gp::cli::add_export_command(app);
#endif
  add_common_flags(app, log_level, version);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; any usage error is bad input (status 2).
    const int code = app.exit(e);
    return code == 0 ? 0 : gp::kExitBadInput;
  }
  try {
    gp::setup_logging("graphprox", log_level);
#ifdef GRAPHPROX_WITH_TORCH
    gp::configure_torch_runtime();
#endif
    if (app.got_subcommand("eval")) return eval();
    if (app.got_subcommand("plan")) return plan();
    if (app.got_subcommand("render")) return render();
    if (app.got_subcommand("bench")) return bench();
    if (app.got_subcommand("train")) return train();
    if (app.got_subcommand("monitor")) return monitor();
    if (app.got_subcommand("package")) return package();
    if (app.got_subcommand("plot")) return plot();
    if (app.got_subcommand("check")) return check();
    if (app.got_subcommand("report")) return report();
#ifdef GRAPHPROX_WITH_TORCH
    if (app.got_subcommand("export")) return export_policy();
#endif
  } catch (const gp::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return gp::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 1;
  }
  return gp::kExitBadInput;
}
