// graphprox-bench: `graphprox bench`, which runs this executable with its own
// command line (`graphprox bench sim ...`), so the help, output and exit
// status are the same whichever of the two was started.

#include "bench/bench_command.h"
#include "cli/command_line.h"

int main(int argc, char** argv) {
  gp::cli::CommandLine command_line;
  command_line.add("bench", gp::bench::add_bench_command(command_line.app()));
  return command_line.run(argc, argv);
}
