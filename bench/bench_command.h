#pragma once
// graphprox bench: registers the throughput benchmarks (sim, planners,
// transport; with LibTorch also model, learner, flood, soak) on the command
// line. Prints, asserts nothing.

#include <CLI/CLI.hpp>

#include "cli/commands.h"

namespace gp::bench {

cli::Action add_bench_command(CLI::App& app);

}  // namespace gp::bench
