// Conventions every `graphprox` subcommand follows, run as a user would:
// --log-level and --version after the subcommand, NO_COLOR, one list of every
// method in the unknown-method error, and monitor --timeout on its own.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "run_command.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using gp::test::contains;
using gp::test::RunResult;
using gp::test::shell_quote;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const fs::path kDataDir = GRAPHPROX_DATA_DIR;
const std::string kMap = (kDataDir / "warehouse-10-20-10-2-1.map").string();

RunResult run(const std::vector<std::string>& args) {
  std::vector<std::string> argv{kBinary};
  argv.insert(argv.end(), args.begin(), args.end());
  return gp::test::run_command(argv);
}

// A one-episode eval that logs at info level ("evaluating random ...").
std::vector<std::string> small_eval() {
  return {"eval", "--method", "random", "--map", kMap, "--agents", "3", "--episodes", "1"};
}

// `env_assignments` then graphprox `args`, on a terminal: script(1) runs it
// on a pseudo-terminal, so stderr is a tty (TERM names one spdlog colours).
RunResult run_on_terminal(const std::string& env_assignments,
                          const std::vector<std::string>& args) {
  std::string cmd = "env TERM=xterm " + env_assignments + " " + shell_quote(kBinary);
  for (const std::string& a : args) cmd += " " + shell_quote(a);
  return gp::test::run_command({"script", "-qefc", cmd, "/dev/null"});
}

class CliConventionsTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs::exists(kBinary)) << kBinary << " was not built"; }
};

TEST_F(CliConventionsTest, LogLevelWorksBeforeAndAfterTheSubcommand) {
  std::vector<std::string> args = small_eval();
  RunResult r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "[info] evaluating random")) << r.output;

  args.insert(args.begin() + 1, {"--log-level", "warn"});
  r = run(args);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "[info]")) << r.output;
  EXPECT_TRUE(contains(r.output, "random")) << r.output;  // the table still prints

  std::vector<std::string> before = small_eval();
  before.insert(before.begin(), {"--log-level", "warn"});
  r = run(before);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "[info]")) << r.output;

  r = run({"eval", "--log-level", "loud", "--method", "random", "--map", kMap, "--agents", "3"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "loud")) << r.output;
}

TEST_F(CliConventionsTest, EverySubcommandsHelpShowsLogLevelAndVersion) {
  for (const std::vector<std::string>& sub :
       std::vector<std::vector<std::string>>{{"eval"},
                                             {"check"},
                                             {"monitor"},
                                             {"plan"},
                                             {"render"},
                                             {"plot"},
                                             {"bench"},
                                             {"bench", "sim"}}) {
    std::vector<std::string> args = sub;
    args.push_back("--help");
    SCOPED_TRACE(args.front());
    const RunResult r = run(args);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "--log-level")) << r.output;
    EXPECT_TRUE(contains(r.output, "--version")) << r.output;
  }
}

TEST_F(CliConventionsTest, VersionAfterAnySubcommand) {
  const std::regex version(R"(^graphprox [0-9]+\.[0-9]+\.[0-9]+)");
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"eval", "--version"},
                                             {"monitor", "--version"},
                                             {"check", "--version"},
                                             {"bench", "sim", "--version"},
                                             {"eval", "--method", "random", "--version"}}) {
    SCOPED_TRACE(args.front());
    const RunResult r = run(args);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, version)) << r.output;
  }
}

// An ANSI colour (SGR) sequence; cursor moves such as the progress line's
// clear-to-end-of-line are not colour.
bool has_colour(const std::string& text) {
  return std::regex_search(text, std::regex("\x1b\\[[0-9;]*m"));
}

TEST_F(CliConventionsTest, NoColorTurnsOffColourInTheLogOnATerminal) {
  ASSERT_EQ(system("command -v script > /dev/null"), 0) << "script(1) is needed";
  const std::vector<std::string> args = small_eval();
  const RunResult coloured = run_on_terminal("", args);
  ASSERT_EQ(coloured.status, 0) << coloured.output;
  ASSERT_TRUE(contains(coloured.output, "evaluating random")) << coloured.output;
  EXPECT_TRUE(has_colour(coloured.output)) << "no colour on a terminal:\n" << coloured.output;

  const RunResult plain = run_on_terminal("NO_COLOR=1", args);
  ASSERT_EQ(plain.status, 0) << plain.output;
  EXPECT_TRUE(contains(plain.output, "[info] evaluating random")) << plain.output;
  EXPECT_FALSE(has_colour(plain.output)) << plain.output;

  // no-color.org: set to an empty string it asks for nothing.
  const RunResult empty = run_on_terminal("NO_COLOR=", args);
  ASSERT_EQ(empty.status, 0) << empty.output;
  EXPECT_TRUE(has_colour(empty.output)) << empty.output;
}

TEST_F(CliConventionsTest, UnknownMethodListsEveryMethodLearnedOnesToo) {
  for (const std::string command : {"eval", "render", "plan"}) {
    SCOPED_TRACE(command);
    // The method is refused before anything is written.
    const std::string out = command == "eval" ? "--json" : "--out";
    const RunResult r = run({command, "--method", "teleport", "--map", kMap, "--agents", "3", out,
                             "/nonexistent-dir/out"});
    EXPECT_EQ(r.status, 2) << r.output;
    for (const char* m : {"teleport", "random", "greedy", "pibt", "cbs", "lacam", "graphprox",
                          "mappo", "graphprox+shield"}) {
      EXPECT_TRUE(contains(r.output, m)) << m << " missing from:\n" << r.output;
    }
  }
  const RunResult typo =
      run({"eval", "--method", "grredy", "--map", kMap, "--agents", "3", "--episodes", "1"});
  EXPECT_EQ(typo.status, 2) << typo.output;
  EXPECT_TRUE(contains(typo.output, "did you mean 'greedy'?")) << typo.output;
  const RunResult shield =
      run({"eval", "--method", "mappo+shields", "--map", kMap, "--agents", "3", "--episodes", "1"});
  EXPECT_EQ(shield.status, 2) << shield.output;
  EXPECT_TRUE(contains(shield.output, "did you mean 'mappo+shield'?")) << shield.output;
}

// No learner has this run id: the monitor gives up after --timeout even
// without --once. `timeout` stops a monitor that would wait for ever (124).
TEST_F(CliConventionsTest, MonitorTimeoutWithoutOnceGivesUp) {
  const std::string run_id = "nobody-" + std::to_string(getpid());
  for (const char* mode : {"--plain", "--json"}) {
    SCOPED_TRACE(mode);
    const RunResult r = gp::test::run_command(
        {"timeout", "120", kBinary, "monitor", "--run-id", run_id, "--timeout", "1", mode});
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_TRUE(contains(r.output, "no status from run '" + run_id + "'")) << r.output;
    EXPECT_TRUE(contains(r.output, "within 1 s")) << r.output;
  }
  const RunResult help = run({"monitor", "--help"});
  EXPECT_TRUE(contains(help.output, "Give up (exit 1) when no status arrived")) << help.output;
}

}  // namespace
