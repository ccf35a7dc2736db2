// graphprox: the user's command line.

#include <string>

#include "cli/command_line.h"
#include "cli/commands.h"

namespace {

// The command line quoted the way a shell reads it back (for the report's header).
std::string quoted_command_line(int argc, char** argv) {
  std::string command_line = "graphprox";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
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
  return command_line;
}

}  // namespace

int main(int argc, char** argv) {
  gp::cli::CommandLine command_line;
  CLI::App& app = command_line.app();
  command_line.add("eval", gp::cli::add_eval_command(app));
  command_line.add("plan", gp::cli::add_plan_command(app));
  command_line.add("render", gp::cli::add_render_command(app));
  command_line.add("bench", gp::cli::add_bench_command(app, argc, argv));
  command_line.add("train", gp::cli::add_train_command(app));
  command_line.add("monitor", gp::cli::add_monitor_command(app));
  command_line.add("package", gp::cli::add_package_command(app));
  command_line.add("plot", gp::cli::add_plot_command(app));
  command_line.add("check", gp::cli::add_check_command(app));
  command_line.add("report", gp::cli::add_report_command(app, quoted_command_line(argc, argv)));
#ifdef GRAPHPROX_WITH_TORCH
  command_line.add("export", gp::cli::add_export_command(app));
#endif
  return command_line.run(argc, argv);
}
