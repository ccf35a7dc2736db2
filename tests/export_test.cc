// `graphprox export` as a user runs it, and the exported file checked by the
// Python loader with Debian's python3-torch.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_command.h"
#include "test_support.h"

namespace gp {
namespace {

using gp::test::contains;
using gp::test::slurp;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const std::string kConfig = std::string(GRAPHPROX_SOURCE_DIR) + "/configs/warehouse40-30.textproto";
const std::string kScript = std::string(GRAPHPROX_SOURCE_DIR) + "/deploy/python/load_policy.py";

class ExportTest : public test::TempDirTest {
 protected:
  test::RunResult graphprox(std::vector<std::string> args) {
    args.insert(args.begin(), kBinary);
    return test::run_command(args);
  }
};

TEST_F(ExportTest, FreshNetworkExportsAndPassesThePythonCheck) {
  const std::string out = path("policy.pt");
  const test::RunResult r = graphprox({"export", "--config", kConfig, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "30 robots")) << r.output;
  const test::RunResult check = test::run_command({"/usr/bin/python3", kScript, out, "--check"});
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_TRUE(contains(check.output, "graphprox model")) << check.output;
}

TEST_F(ExportTest, MappoCnnExportsAndPassesThePythonCheck) {
  const std::string config = write("mappo.textproto", R"(
map { warehouse { width: 16 height: 12 aisle_width: 2 shelf_depth: 2 shelf_length: 4 } }
tasks { random {} }
robots: 6
model { mappo_cnn { } }
)");
  const std::string out = path("mappo.pt");
  const test::RunResult r = graphprox({"export", "--config", config, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "6 robots")) << r.output;
  const test::RunResult check = test::run_command({"/usr/bin/python3", kScript, out, "--check"});
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_TRUE(contains(check.output, "mappo_cnn model")) << check.output;
}

TEST_F(ExportTest, ReExportingAPolicyFileGivesTheSameFile) {
  const std::string first = path("a.pt"), second = path("b.pt");
  ASSERT_EQ(graphprox({"export", "--config", kConfig, "--out", first}).status, 0);
  const test::RunResult r =
      graphprox({"export", "--config", kConfig, "--from", first, "--out", second});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(slurp(first), slurp(second));
}

TEST_F(ExportTest, BadInputExitsTwoNamingTheProblem) {
  const std::string garbage = write("garbage.pt", "no policy here");
  test::RunResult r =
      graphprox({"export", "--config", kConfig, "--from", garbage, "--out", path("x.pt")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, garbage)) << r.output;

  r = graphprox({"export", "--config", path("missing.textproto"), "--out", path("x.pt")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "missing.textproto")) << r.output;

  r = graphprox({"export", "--config", kConfig, "--out", path("no/such/dir/x.pt")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "no/such/dir/x.pt")) << r.output;

  r = graphprox({"export", "--out", path("x.pt")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path("x.pt")));
}

TEST_F(ExportTest, EvalRunsTheExportedPolicy) {
  const std::string policy = path("policy.pt"), json = path("eval.json");
  ASSERT_EQ(graphprox({"export", "--config", kConfig, "--out", policy}).status, 0);
  test::RunResult r =
      graphprox({"eval", "--method", "graphprox,greedy", "--policy", policy, "--config", kConfig,
                 "--episodes", "2", "--max-steps", "20", "--json", json});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(slurp(json), "\"graphprox\"")) << slurp(json);

  r = graphprox({"eval", "--method", "graphprox", "--config", kConfig, "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--policy")) << r.output;

  r = graphprox({"eval", "--method", "mappo", "--policy", "mappo=" + policy, "--config", kConfig,
                 "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, policy)) << r.output;
}

}  // namespace
}  // namespace gp
