// Every policy committed under policies/ (a `graphprox package`
// folder) loads and evaluates a few episodes of its own config through the
// command line, as RESULTS.md's command does.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "json_reader.h"
#include "run_command.h"
#include "svg_summary.h"
#include "test_support.h"

namespace gp {
namespace {

using gp::test::slurp;

namespace fs = std::filesystem;

const fs::path kPolicies = fs::path(GRAPHPROX_SOURCE_DIR) / "policies";

std::vector<fs::path> committed() {
  std::vector<fs::path> out;
  if (fs::exists(kPolicies)) {
    for (const auto& e : fs::directory_iterator(kPolicies))
      if (fs::exists(e.path() / "policy.pt")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(CommittedPolicies, EachEvaluatesAFewEpisodesOfItsConfig) {
  const std::vector<fs::path> dirs = committed();
  ASSERT_FALSE(dirs.empty()) << "no packaged policy under " << kPolicies;
  for (const fs::path& dir : dirs) {
    SCOPED_TRACE(dir.string());
    for (const char* f : {"config.textproto", "summary.json", "curve.jsonl"})
      EXPECT_TRUE(fs::exists(dir / f)) << f;
    const test::Json summary = test::parse_json(slurp(dir / "summary.json"));
    const std::string method = summary["model"].string == "mappo_cnn" ? "mappo" : "graphprox";
    const fs::path out =
        fs::temp_directory_path() / ("committed-" + std::to_string(getpid()) + ".json");
    const test::RunResult r = test::run_command(
        {std::string(GRAPHPROX_BIN_DIR) + "/graphprox", "eval", "--method", method, "--policy",
         (dir / "policy.pt").string(), "--config", (dir / "config.textproto").string(),
         "--episodes", "2", "--max-steps", "100", "--json", out.string()});
    ASSERT_EQ(r.status, 0) << r.output;
    const test::Json j = test::parse_json(slurp(out));
    fs::remove(out);
    const test::Json& m = j["methods"][method];
    EXPECT_EQ(m["policy"].string, (dir / "policy.pt").string());
    EXPECT_EQ(m["episodes"].number, 2);
    EXPECT_GE(m["success_rate"]["mean"].number, 0.0);
    EXPECT_LE(m["success_rate"]["mean"].number, 100.0);
  }
}

// policies/graphprox is the general policy: a learned method given no
// --policy runs it, and the eval JSON says so.
// policies/graphprox, and policies/mappo once the baseline is committed.
TEST(CommittedPolicies, TheGeneralPoliciesAreTheDefaultsOfTheirMethods) {
  const fs::path general = kPolicies / "graphprox" / "policy.pt";
  const fs::path mappo = kPolicies / "mappo" / "policy.pt";
  ASSERT_TRUE(fs::exists(general));
  const bool with_mappo = fs::exists(mappo);
  const fs::path out =
      fs::temp_directory_path() / ("default-policy-" + std::to_string(getpid()) + ".json");
  const test::RunResult r = test::run_command(
      {std::string(GRAPHPROX_BIN_DIR) + "/graphprox", "eval", "--method",
       with_mappo ? "graphprox,mappo+pibt,pibt" : "graphprox,pibt", "--config",
       (fs::path(GRAPHPROX_SOURCE_DIR) / "configs" / "quickstart.textproto").string(), "--episodes",
       "1", "--max-steps", "50", "--json", out.string()});
  ASSERT_EQ(r.status, 0) << r.output;
  const test::Json j = test::parse_json(slurp(out));
  fs::remove(out);
  EXPECT_EQ(fs::path(j["methods"]["graphprox"]["policy"].string), general);
  if (with_mappo) {
    EXPECT_EQ(fs::path(j["methods"]["mappo+pibt"]["policy"].string), mappo);
  }
  EXPECT_FALSE(j["methods"]["pibt"].has("policy"));
}

TEST(CommittedPolicies, EachRendersAnEpisodeOfItsConfig) {
  for (const fs::path& dir : committed()) {
    SCOPED_TRACE(dir.string());
    const test::Json summary = test::parse_json(slurp(dir / "summary.json"));
    const std::string method = summary["model"].string == "mappo_cnn" ? "mappo" : "graphprox";
    const fs::path out =
        fs::temp_directory_path() / ("committed-" + std::to_string(getpid()) + ".svg");
    const test::RunResult r = test::run_command(
        {std::string(GRAPHPROX_BIN_DIR) + "/graphprox", "render", "--method", method, "--policy",
         (dir / "policy.pt").string(), "--config", (dir / "config.textproto").string(),
         "--max-steps", "100", "--out", out.string()});
    ASSERT_EQ(r.status, 0) << r.output;
    const test::Json svg = test::svg_summary(out.string());
    fs::remove(out);
    const std::string config = slurp(dir / "config.textproto");
    std::smatch robots;
    ASSERT_TRUE(std::regex_search(config, robots, std::regex("\\brobots: (\\d+)")));
    EXPECT_EQ(svg["moving_robots"].number, std::stoi(robots[1]));
    EXPECT_TRUE(svg["animation_problems"].array.empty());
  }
}

}  // namespace
}  // namespace gp
