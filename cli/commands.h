#pragma once
// Subcommands of the `graphprox` command line. Each add_* registers its
// options on the app and returns the action to run when it was chosen; the
// action returns the process exit status.

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace gp::cli {

using Action = std::function<int()>;

// `graphprox bench`'s line in the help; bench/ registers the benchmarks.
inline const char* const kBenchSummary = "Print throughput figures";

Action add_eval_command(CLI::App& app);
// Runs graphprox-bench from beside this executable with argv (bench/).
Action add_bench_command(CLI::App& app, int argc, char** argv);
Action add_plan_command(CLI::App& app);
Action add_render_command(CLI::App& app);
Action add_monitor_command(CLI::App& app);
Action add_train_command(CLI::App& app);
Action add_package_command(CLI::App& app);
Action add_plot_command(CLI::App& app);
Action add_check_command(CLI::App& app);
// `command_line` is quoted in the page's header.
Action add_report_command(CLI::App& app, std::string command_line);
#ifdef GRAPHPROX_WITH_TORCH
Action add_export_command(CLI::App& app);  // needs LibTorch
#endif

}  // namespace gp::cli
