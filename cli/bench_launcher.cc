// graphprox bench: the benchmarks are graphprox-bench (bench/), beside this
// executable, because they run the actor's and the learner's code in-process
// and cli/ depends on common/ only. This subcommand replaces the process with
// graphprox-bench and the same arguments, so the help, output, signals and
// exit status are graphprox-bench's own.

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "util/child_process.h"

namespace gp::cli {

Action add_bench_command(CLI::App& app, int argc, char** argv) {
  CLI::App* cmd = app.add_subcommand("bench", kBenchSummary);
  // Everything after `bench`, --help too, is graphprox-bench's to read.
  cmd->prefix_command();
  cmd->set_help_flag();
  const std::vector<std::string> args(argv, argv + argc);
  return [args]() -> int {
    const std::string path = own_executable_dir() + "/graphprox-bench";
    std::vector<char*> c_args;
    for (const std::string& a : args) c_args.push_back(const_cast<char*>(a.c_str()));
    c_args.push_back(nullptr);
    execv(path.c_str(), c_args.data());
    std::cerr << "error: cannot run " << path << ": " << std::strerror(errno)
              << " (graphprox bench needs graphprox-bench beside graphprox; the graphprox "
                 "target builds both)\n";
    return 1;
  };
}

}  // namespace gp::cli
