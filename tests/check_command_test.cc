// `graphprox check --config F`, run as a user would: every config the
// repository ships passes with a summary, broken ones exit 2 with the
// file, line and field, and nothing is run or written.

#include <gtest/gtest.h>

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
using gp::test::slurp;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const fs::path kDataDir = GRAPHPROX_DATA_DIR;
const fs::path kSourceDir = GRAPHPROX_SOURCE_DIR;

RunResult check(const std::string& config) {
  return gp::test::run_command({kBinary, "check", "--config", config});
}

class CheckCommandTest : public gp::test::TempDirTest {
 protected:
  void SetUp() override {
    gp::test::TempDirTest::SetUp();
    ASSERT_TRUE(fs::exists(kBinary)) << kBinary << " was not built";
  }
};

TEST_F(CheckCommandTest, EveryShippedConfigPassesWithASummary) {
  int checked = 0;
  // The configs and the config each committed policy was trained with.
  std::vector<fs::path> configs;
  for (const char* folder : {"configs", "policies"})
    for (const auto& entry : fs::recursive_directory_iterator(kSourceDir / folder))
      if (entry.path().extension() == ".textproto") configs.push_back(entry.path());
  for (const fs::path& path : configs) {
    const fs::directory_entry entry(path);
    const std::string config = entry.path().string();
    SCOPED_TRACE(config);
    const RunResult r = check(config);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r.output, config + ": ok")) << r.output;
    std::smatch id;
    const std::string text = slurp(entry.path());
    const std::string run_id =
        std::regex_search(text, id, std::regex("run_id: \"([^\"]+)\"")) ? id[1].str() : "graphprox";
    EXPECT_TRUE(contains(r.output, "run id:  " + run_id + "\n")) << r.output;
    std::smatch robots;
    ASSERT_TRUE(std::regex_search(text, robots, std::regex("\nrobots: ([0-9]+)")));
    EXPECT_TRUE(contains(r.output, "robots:  " + robots[1].str() + " (at most ")) << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("[0-9]+x[0-9]+, [0-9]+ free cells")))
        << r.output;
    EXPECT_TRUE(std::regex_search(r.output, std::regex("model:   (graphprox|mappo_cnn) \\(")))
        << r.output;
    EXPECT_TRUE(contains(r.output, "budget:  ")) << r.output;
    ++checked;
  }
  EXPECT_GE(checked, 10) << "configs/ and policies/ should hold the shipped configs";
}

TEST_F(CheckCommandTest, SummaryOfTheQuickstart) {
  const RunResult r = check((kSourceDir / "configs" / "quickstart.textproto").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "run id:  quickstart\n")) << r.output;
  EXPECT_TRUE(contains(r.output, "         20x12, ")) << r.output;
  EXPECT_TRUE(contains(r.output, "robots:  4 ")) << r.output;
  EXPECT_TRUE(contains(r.output, "budget:  60000 env steps; episodes of at most 64 steps"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "eval:    100 episodes, seed 1")) << r.output;
}

TEST_F(CheckCommandTest, BrokenConfigsExitTwoNamingFileLineAndField) {
  struct Case {
    std::string text, expected;
  };
  const std::string map = "map { warehouse { width: 40 height: 40 } }\n";
  const std::vector<Case> cases = {
      {map + "robots: 3\nsim { max_step: 9 }\n", ":3:7: sim.max_step"},
      {map + "robots: 3\nactor { envs: -3 }\n", "actor.envs: must be in 1..4096, got -3"},
      {map + "robots: 3\nppo {\n  epochs: 2\n", ":3:5: ppo: `{` opened at line 3 is never closed"},
      {map + "robots: 5000\n", ":2: robots: 5000 robots"},
      {"map { file: \"absent.map\" }\nrobots: 3\n", ":1: map.file: no such file"},
      {"robots: 3\n", "map: required"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string config = write("bad.textproto", c.text);
    const RunResult r = check(config);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r.output, config)) << r.output;
    EXPECT_TRUE(contains(r.output, c.expected)) << r.output;
    EXPECT_FALSE(contains(r.output, ": ok")) << r.output;
  }
}

// A referenced file is opened and parsed: a malformed map or scenario names
// that file and its line; a scenario row on a wall too.
TEST_F(CheckCommandTest, ReferencedFilesAreReadAndParsed) {
  const std::string map = write("m.map", "type octile\nheight 1\nwidth 2\nmap\n..\n..\n");
  RunResult r = check(write("m.textproto", "map { file: \"m.map\" }\nrobots: 1\n"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, map + ":6:")) << r.output;

  write("ok.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n");
  const std::string scen = write(
      "s.scen", "version 1\n0\tok.map\t3\t2\t0\t0\t2\t0\t2\n0\tok.map\t3\t2\t1\t1\t0\t0\t1\n");
  r = check(
      write("s.textproto",
            "map { file: \"ok.map\" }\ntasks { scenario { file: \"s.scen\" } }\nrobots: 2\n"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, scen + ":3:")) << r.output;
}

TEST_F(CheckCommandTest, NeedsAConfig) {
  RunResult r = gp::test::run_command({kBinary, "check"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--config")) << r.output;
  r = check(path("absent.textproto"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "absent.textproto")) << r.output;
}

}  // namespace
