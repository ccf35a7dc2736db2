// `graphprox plot`, run as a user would on the logs in tests/data/plot: the
// SVG is well-formed XML (Python's parser), holds one curve per run per panel
// with the right points, and bad input exits 2 naming the file and line,
// writing nothing.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.h"
#include "test_support.h"

namespace {

using gp::test::contains;
using gp::test::slurp;

namespace fs = std::filesystem;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const fs::path kSourceDir = GRAPHPROX_SOURCE_DIR;
const std::string kResumed = (kSourceDir / "tests/data/plot/resumed-run").string();
const std::string kOldPackage = (kSourceDir / "tests/data/plot/old-package").string();

// Parses an SVG with a real XML parser and prints one line per panel,
// "title|run=points|...", then "legend|name|...".
const char* const kSummarise = R"(
import sys, xml.etree.ElementTree as ET
ns = '{http://www.w3.org/2000/svg}'
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == ns + 'svg', root.tag
for g in root.iter(ns + 'g'):
    if g.get('class') == 'panel':
        parts = [g.find(ns + 'text').text]
        for s in g:
            if s.get('class') == 'series':
                n = len(s.get('points').split()) if s.tag == ns + 'polyline' else 1
                parts.append(s.find(ns + 'title').text + '=' + str(n))
        print('|'.join(parts))
for g in root.iter(ns + 'g'):
    if g.get('class') == 'legend':
        print('|'.join(['legend'] + [t.text for t in g.findall(ns + 'text')]))
)";

gp::test::RunResult plot(const std::vector<std::string>& args) {
  std::vector<std::string> argv{kBinary, "plot"};
  argv.insert(argv.end(), args.begin(), args.end());
  return gp::test::run_command(argv);
}

std::vector<std::string> summarise(const std::string& svg) {
  const gp::test::RunResult r = gp::test::run_command({"/usr/bin/python3", "-c", kSummarise, svg});
  EXPECT_EQ(r.status, 0) << r.output;
  std::vector<std::string> lines;
  std::istringstream in(r.output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class PlotCliTest : public gp::test::TempDirTest {
 protected:
  void SetUp() override {
    gp::test::TempDirTest::SetUp();
    ASSERT_TRUE(fs::exists(kBinary)) << kBinary << " was not built";
  }

  // Runs `args` expecting exit status 2, a message holding `message`, and
  // no output file.
  void expect_bad_input(const std::vector<std::string>& args, const std::string& message) {
    std::vector<std::string> all = args;
    all.insert(all.end(), {"--out", path("out.svg")});
    const gp::test::RunResult r = plot(all);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r.output, message)) << r.output;
    EXPECT_FALSE(fs::exists(path("out.svg")));
  }
};

TEST_F(PlotCliTest, EveryPanelHasOneCurvePerRunWithoutEmptyOrSupersededRows) {
  const std::string out = path("curves.svg");
  const gp::test::RunResult r = plot({kResumed, kOldPackage, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "2 superseded by a resumed learner")) << r.output;
  // resumed-run: 6 rows after the resume; episodes ended in 3 of them,
  // updates in 4 (its entropy null and approx KL "NaN" once each).
  // old-package: makespan 0 in 2 of its 4 rows.
  EXPECT_EQ(summarise(out), (std::vector<std::string>{
                                "success rate|resumed-run=3|old-package=2",
                                "episode return|resumed-run=3|old-package=2",
                                "makespan|resumed-run=3|old-package=2",
                                "collisions|resumed-run=3|old-package=2",
                                "policy loss|resumed-run=4|old-package=4",
                                "value loss|resumed-run=4|old-package=4",
                                "entropy|resumed-run=3|old-package=4",
                                "approx KL|resumed-run=3|old-package=4",
                                "samples/s|resumed-run=4|old-package=4",
                                "legend|resumed-run|old-package",
                            }));
  const std::string svg = slurp(out);
  EXPECT_TRUE(contains(svg, ">environment steps</text>"));
  EXPECT_TRUE(contains(svg, ">Learning curves by environment steps</text>"));
  EXPECT_FALSE(contains(svg, "<script"));
}

TEST_F(PlotCliTest, NamesMetricsWallClockAndTitle) {
  const std::string out = path("named.svg");
  const gp::test::RunResult r =
      plot({"new=" + kResumed, "old=" + kOldPackage + "/curve.jsonl", "--metrics",
            "entropy, success_rate", "--x", "wall", "--title", "A & B", "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(summarise(out),
            (std::vector<std::string>{"entropy|new=3|old=4", "success rate|new=3|old=2",
                                      "legend|new|old"}));
  const std::string svg = slurp(out);
  EXPECT_TRUE(contains(svg, ">wall-clock time (s)</text>"));
  EXPECT_TRUE(contains(svg, ">A &amp; B</text>"));
}

TEST_F(PlotCliTest, TheCommittedPoliciesCurves) {
  const std::string out = path("policies.svg");
  const std::string dir = (kSourceDir / "policies").string();
  const gp::test::RunResult r =
      plot({dir + "/warehouse40-30-graphprox", dir + "/warehouse40-30-mappo", "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> lines = summarise(out);
  ASSERT_EQ(lines.size(), 10u);
  for (size_t i = 0; i < 9; ++i) {
    EXPECT_TRUE(contains(lines[i], "|warehouse40-30-graphprox=")) << lines[i];
    EXPECT_TRUE(contains(lines[i], "|warehouse40-30-mappo=")) << lines[i];
  }
}

TEST_F(PlotCliTest, ALiveRunsCutLastLineIsAWarning) {
  const std::string out = path("live.svg");
  const gp::test::RunResult r =
      plot({(kSourceDir / "tests/data/plot/live.jsonl").string(), "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "live.jsonl:3: skipping the last line")) << r.output;
  EXPECT_EQ(summarise(out).front(), "success rate|live=2");
}

TEST_F(PlotCliTest, BadInputExitsTwoAndWritesNothing) {
  const std::string broken = (kSourceDir / "tests/data/plot/broken.jsonl").string();
  expect_bad_input({kResumed, broken}, "broken.jsonl:3:");
  expect_bad_input({kResumed, write("empty/metrics.jsonl", "")}, "holds no status rows");
  expect_bad_input({path("missing")}, path("missing") + ": no such file or folder");
  expect_bad_input({kResumed, "x=" + kResumed + "/metrics.jsonl", "x=" + kOldPackage},
                   "run name 'x' is given twice");
  write("copy/resumed-run/metrics.jsonl", slurp(kResumed + "/metrics.jsonl"));
  expect_bad_input({kResumed, path("copy/resumed-run")}, "run name 'resumed-run' is given twice");
  expect_bad_input({kResumed, "--metrics", "success_rate,speed"},
                   "unknown metric 'speed'; valid: success_rate, episode_return");
  expect_bad_input({kResumed, "--x", "time"}, "--x");
  expect_bad_input({}, "runs");
  // --out in a folder that does not exist.
  const gp::test::RunResult r = plot({kResumed, "--out", path("no/such/dir/out.svg")});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--out")) << r.output;
  EXPECT_FALSE(fs::exists(path("no")));
}

TEST_F(PlotCliTest, AnEarlierPictureSurvivesAFailedRun) {
  const std::string out = write("kept.svg", "earlier");
  const gp::test::RunResult r =
      plot({(kSourceDir / "tests/data/plot/broken.jsonl").string(), "--out", out});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(slurp(out), "earlier");
  // No temporary file left beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// `graphprox package` keeps `episodes` in curve.jsonl, and plot reads the
// package (package checks the policy, so a freshly exported one).
TEST_F(PlotCliTest, APackagedCurveKeepsEpisodes) {
#ifndef GRAPHPROX_WITH_TORCH
  GTEST_SKIP() << "export and package read and write policy files, which needs LibTorch";
#endif
  const std::string run = path("run");
  write("run/metrics.jsonl", slurp(kResumed + "/metrics.jsonl"));
  const gp::test::RunResult e =
      gp::test::run_command({kBinary, "export", "--config",
                             std::string(GRAPHPROX_SOURCE_DIR) + "/configs/quickstart.textproto",
                             "--out", path("run/policy.pt")});
  ASSERT_EQ(e.status, 0) << e.output;
  write("run/config.textproto", "");
  write("run/summary.json", "{\"env_steps\": 5000}\n");
  const gp::test::RunResult p = gp::test::run_command(
      {kBinary, "package", "--run-dir", run, "--out", path("pkg"), "--curve-points", "100"});
  ASSERT_EQ(p.status, 0) << p.output;
  const std::string curve = slurp(path("pkg/curve.jsonl"));
  EXPECT_TRUE(contains(curve, "\"episodes\":4")) << curve;
  const gp::test::RunResult r =
      plot({path("pkg"), "--metrics", "makespan", "--out", path("p.svg")});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(summarise(path("p.svg")).front(), "makespan|pkg=3");
}

}  // namespace
