// The `graphprox` binary, run as a user would: exit statuses, messages and
// the eval JSON (docs/design.md, "Eval JSON").

#include <gtest/gtest.h>

#include <stdlib.h>
#include <sys/wait.h>
#include "json_reader.h"
#include "run_command.h"
#include "svg_summary.h"
#include "test_support.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using gp::test::contains;
using gp::test::slurp;

namespace fs = std::filesystem;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const fs::path kDataDir = GRAPHPROX_DATA_DIR;
const fs::path kSourceDir = GRAPHPROX_SOURCE_DIR;
const std::string kMap = (kDataDir / "warehouse-10-20-10-2-1.map").string();
const std::string kScen = (kDataDir / "warehouse-10-20-10-2-1-random-1.scen").string();

using gp::test::Json;
using gp::test::parse_json;
using gp::test::RunResult;

// Runs graphprox with `args`; stderr joins stdout unless `with_stderr` is false.
RunResult run(const std::vector<std::string>& args, bool with_stderr = true) {
  std::vector<std::string> argv{kBinary};
  argv.insert(argv.end(), args.begin(), args.end());
  return gp::test::run_command(argv, with_stderr);
}

class CliTest : public gp::test::TempDirTest {
 protected:
  void SetUp() override {
    gp::test::TempDirTest::SetUp();
    ASSERT_TRUE(fs::exists(kBinary)) << kBinary << " was not built";
  }

  // eval --method random on the MovingAI files with 30 robots; returns the JSON.
  Json eval_movingai(int seed, const std::string& out_name) {
    const std::string out = path(out_name);
    const RunResult r =
        run({"eval", "--method", "random", "--map", kMap, "--scen", kScen, "--agents", "30",
             "--episodes", "10", "--seed", std::to_string(seed), "--json", out});
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "random")) << r.output;  // the table
    return parse_json(slurp(out));
  }
};

// Checks {"mean": m, "std": s} with m, s numbers, std >= 0.
void expect_mean_std(const Json& method, const std::string& key) {
  SCOPED_TRACE(key);
  ASSERT_TRUE(method.has(key));
  const Json& v = method[key];
  ASSERT_EQ(v.type, Json::Type::kObject);
  ASSERT_TRUE(v.has("mean"));
  ASSERT_TRUE(v.has("std"));
  EXPECT_EQ(v["mean"].type, Json::Type::kNumber);
  EXPECT_EQ(v["std"].type, Json::Type::kNumber);
  EXPECT_GE(v["std"].number, 0.0);
}

const char* const kStatKeys[] = {"success_rate", "all_success_rate", "makespan",    "sum_of_costs",
                                 "collisions",   "avg_path_length",  "decision_ms", "solve_s"};

// ---------------------------------------------------------------- help, version, usage

TEST_F(CliTest, HelpExitsZero) {
  const RunResult r = run({"--help"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "eval")) << r.output;
  EXPECT_TRUE(contains(r.output, "bench")) << r.output;
  const RunResult sub = run({"eval", "--help"});
  EXPECT_EQ(sub.status, 0) << sub.output;
  EXPECT_TRUE(contains(sub.output, "--method")) << sub.output;
  EXPECT_TRUE(contains(sub.output, "--agents")) << sub.output;
}

TEST_F(CliTest, VersionExitsZero) {
  const RunResult r = run({"--version"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(graphprox [0-9]+\.[0-9]+\.[0-9]+)")))
      << r.output;
}

TEST_F(CliTest, NoSubcommandIsBadInput) {
  const RunResult r = run({});
  EXPECT_EQ(r.status, 2) << r.output;
}

// ---------------------------------------------------------------- eval

TEST_F(CliTest, EvalOnMovingAiFilesWritesTheDesignJson) {
  const Json j = eval_movingai(1, "out.json");
  ASSERT_EQ(j.type, Json::Type::kObject);
  ASSERT_TRUE(j.has("tasks"));
  ASSERT_TRUE(j.has("methods"));
  const Json& tasks = j["tasks"];
  ASSERT_EQ(tasks.type, Json::Type::kObject);
  ASSERT_TRUE(tasks.has("robots"));
  EXPECT_EQ(tasks["robots"].number, 30);
  ASSERT_TRUE(tasks.has("episodes"));
  EXPECT_EQ(tasks["episodes"].number, 10);
  ASSERT_TRUE(tasks.has("seed"));
  EXPECT_EQ(tasks["seed"].number, 1);

  ASSERT_TRUE(j["methods"].has("random"));
  const Json& random = j["methods"]["random"];
  ASSERT_TRUE(random.has("episodes"));
  EXPECT_EQ(random["episodes"].number, 10);
  for (const char* key : kStatKeys) expect_mean_std(random, key);
  ASSERT_TRUE(random.has("timeouts"));
  EXPECT_EQ(random["timeouts"].type, Json::Type::kNumber);
  EXPECT_EQ(random["timeouts"].number, 0);  // a random walk never times out

  // Values within their meaning (percentages, step counts).
  const double success = random["success_rate"]["mean"].number;
  EXPECT_GE(success, 0.0);
  EXPECT_LE(success, 100.0);
  const double all_success = random["all_success_rate"]["mean"].number;
  EXPECT_GE(all_success, 0.0);
  EXPECT_LE(all_success, 100.0);
  const double makespan = random["makespan"]["mean"].number;
  EXPECT_GT(makespan, 0.0);
  EXPECT_LE(makespan, 500.0);  // the default time limit
  EXPECT_GE(random["collisions"]["mean"].number, 0.0);
  EXPECT_GT(random["sum_of_costs"]["mean"].number, 0.0);
}

TEST_F(CliTest, EvalIsDeterministicForASeed) {
  const Json a = eval_movingai(1, "a.json");
  const Json b = eval_movingai(1, "b.json");
  const Json c = eval_movingai(2, "c.json");
  const Json& ra = a["methods"]["random"];
  const Json& rb = b["methods"]["random"];
  const Json& rc = c["methods"]["random"];
  bool other_seed_differs = false;
  for (const char* key : {"success_rate", "all_success_rate", "makespan", "sum_of_costs",
                          "collisions", "avg_path_length"}) {
    SCOPED_TRACE(key);
    EXPECT_EQ(ra[key]["mean"].number, rb[key]["mean"].number);
    EXPECT_EQ(ra[key]["std"].number, rb[key]["std"].number);
    other_seed_differs |= ra[key]["mean"].number != rc[key]["mean"].number;
  }
  EXPECT_TRUE(other_seed_differs) << "seeds 1 and 2 gave identical results";
}

TEST_F(CliTest, EvalWithAShippedConfig) {
  const std::string config = (kSourceDir / "configs" / "warehouse40-30.textproto").string();
  const std::string out = path("config.json");
  const RunResult r =
      run({"eval", "--method", "random", "--config", config, "--episodes", "3", "--json", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = parse_json(slurp(out));
  EXPECT_EQ(j["tasks"]["robots"].number, 30);
  EXPECT_EQ(j["tasks"]["episodes"].number, 3);
  EXPECT_EQ(j["methods"]["random"]["episodes"].number, 3);
  for (const char* key : kStatKeys) expect_mean_std(j["methods"]["random"], key);
}

TEST_F(CliTest, EvalWithAgentsOnTopOfAConfig) {
  const std::string config = (kSourceDir / "configs" / "warehouse40-30.textproto").string();
  const std::string out = path("agents.json");
  const RunResult r = run({"eval", "--method", "random", "--config", config, "--agents", "7",
                           "--episodes", "1", "--json", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(parse_json(slurp(out))["tasks"]["robots"].number, 7);
}

TEST_F(CliTest, EvalReplacesItsJsonOnlyAtTheEndAndChecksItFirst) {
  const std::string config = (kSourceDir / "configs" / "warehouse40-30.textproto").string();
  const std::string out = write("old.json", "earlier results\n");
  const RunResult r = run({"eval", "--method", "random", "--config", config, "--agents", "3",
                           "--episodes", "1", "--json", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(parse_json(slurp(out))["tasks"]["robots"].number, 3);
  // Nowhere to write: refused before any episode, naming the path.
  const std::string nowhere = path("missing-dir/out.json");
  const RunResult bad =
      run({"eval", "--method", "random", "--config", config, "--episodes", "1", "--json", nowhere});
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find(nowhere), std::string::npos) << bad.output;
  EXPECT_EQ(bad.output.find("| random"), std::string::npos) << bad.output;
}

// ---------------------------------------------------------------- bad input: exit 2

TEST_F(CliTest, MalformedMapNamesFileAndLine) {
  const std::string map = write("bad.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.X.\n");
  const RunResult r =
      run({"eval", "--method", "random", "--map", map, "--agents", "2", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, map + ":6:")) << r.output;
  EXPECT_TRUE(contains(r.output, "unknown map character")) << r.output;
}

TEST_F(CliTest, RaggedMapNamesFileAndLine) {
  const std::string map = write("ragged.map", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n");
  const RunResult r =
      run({"eval", "--method", "random", "--map", map, "--agents", "2", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, map + ":6:")) << r.output;
}

TEST_F(CliTest, MalformedScenarioNamesFileAndLine) {
  const std::string scen = write("bad.scen", "version 1\n0\twarehouse.map\t161\t63\t1\n");
  const RunResult r = run({"eval", "--method", "random", "--map", kMap, "--scen", scen, "--agents",
                           "1", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, scen + ":2:")) << r.output;
}

TEST_F(CliTest, ScenarioRowOnAnObstacleNamesFileAndLine) {
  // (0,0) is a wall of the MovingAI warehouse map.
  const std::string scen = write("wall.scen",
                                 "version 1\n"
                                 "0\twarehouse-10-20-10-2-1.map\t161\t63\t143\t57\t10\t16\t1\n"
                                 "0\twarehouse-10-20-10-2-1.map\t161\t63\t0\t0\t10\t17\t1\n");
  const RunResult r = run({"eval", "--method", "random", "--map", kMap, "--scen", scen, "--agents",
                           "2", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, scen + ":3:")) << r.output;
  EXPECT_TRUE(contains(r.output, "obstacle")) << r.output;
}

TEST_F(CliTest, BadConfigNamesFileLineAndField) {
  const std::string config = write("bad.textproto",
                                   "run_id: \"x\"\n"
                                   "map { warehouse { width: 40 height: 40 } }\n"
                                   "robots: 0\n");
  const RunResult r = run({"eval", "--method", "random", "--config", config, "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, config + ":3:")) << r.output;
  EXPECT_TRUE(contains(r.output, "robots")) << r.output;
}

TEST_F(CliTest, ConfigWithUnknownFieldNamesFileLineAndField) {
  const std::string config = write("unknown.textproto",
                                   "map { warehouse { width: 40 height: 40 } }\n"
                                   "robots: 3\n"
                                   "episodes: 4\n");
  const RunResult r = run({"eval", "--method", "random", "--config", config});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, config + ":3:")) << r.output;
  EXPECT_TRUE(contains(r.output, "episodes")) << r.output;
}

TEST_F(CliTest, ConfigWithMalformedMapNamesTheMap) {
  const std::string map = write("m.map", "type octile\nheight 1\nwidth 2\nmap\n..\n..\n");
  const std::string config = write("m.textproto", "map { file: \"m.map\" }\nrobots: 1\n");
  const RunResult r = run({"eval", "--method", "random", "--config", config, "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, map + ":6:")) << r.output;
}

TEST_F(CliTest, MissingConfigOrMapFile) {
  const std::string config = path("absent.textproto");
  RunResult r = run({"eval", "--method", "random", "--config", config});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, config)) << r.output;
  const std::string map = path("absent.map");
  r = run({"eval", "--method", "random", "--map", map, "--agents", "3"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, map)) << r.output;
}

TEST_F(CliTest, MethodListedTwice) {
  const RunResult r = run({"eval", "--method", "random,random", "--map", kMap, "--agents", "5"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "listed twice")) << r.output;
}

TEST_F(CliTest, UnknownMethod) {
  const RunResult r =
      run({"eval", "--method", "teleport", "--map", kMap, "--agents", "3", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "teleport")) << r.output;
  EXPECT_TRUE(contains(r.output, "--method")) << r.output;
}

TEST_F(CliTest, UnknownFlag) {
  const RunResult r = run({"eval", "--method", "random", "--map", kMap, "--agents", "3",
                           "--no-such-flag", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--no-such-flag")) << r.output;
}

TEST_F(CliTest, MissingAgents) {
  const RunResult r = run({"eval", "--method", "random", "--map", kMap, "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--agents")) << r.output;
}

TEST_F(CliTest, TooManyAgentsForTheScenario) {
  const std::string scen = (kDataDir / "random-32-32-20-random-1.scen").string();
  const RunResult r =
      run({"eval", "--method", "random", "--scen", scen, "--agents", "410", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "409")) << r.output;
}

TEST_F(CliTest, BadNumbers) {
  RunResult r =
      run({"eval", "--method", "random", "--map", kMap, "--agents", "0", "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  r = run({"eval", "--method", "random", "--map", kMap, "--agents", "three"});
  EXPECT_EQ(r.status, 2) << r.output;
  r = run({"eval", "--method", "random", "--map", kMap, "--agents", "3", "--episodes", "0"});
  EXPECT_EQ(r.status, 2) << r.output;
}

// ---------------------------------------------------------------- bench

// ---------------------------------------------------------------- plan and planners

// Reads a plan JSON and checks it against the map independently: every path
// starts on its start, ends on its goal, moves one free cell at a time, and
// no two robots share a cell or swap (robots stay on their last cell).
void expect_valid_plan_json(const Json& plan, const std::string& method, size_t robots) {
  ASSERT_EQ(plan["method"].string, method);
  ASSERT_TRUE(plan.has("map"));
  const Json& agents = plan["agents"];
  ASSERT_EQ(agents.array.size(), robots);
  using Cell = std::pair<int, int>;
  std::vector<std::vector<Cell>> paths;
  size_t longest = 0;
  for (const Json& a : agents.array) {
    std::vector<Cell> p;
    for (const Json& c : a["path"].array) {
      p.emplace_back(static_cast<int>(c.array[0].number), static_cast<int>(c.array[1].number));
    }
    ASSERT_FALSE(p.empty());
    EXPECT_EQ(p.front(), Cell(static_cast<int>(a["start"].array[0].number),
                              static_cast<int>(a["start"].array[1].number)));
    EXPECT_EQ(p.back(), Cell(static_cast<int>(a["goal"].array[0].number),
                             static_cast<int>(a["goal"].array[1].number)));
    for (size_t t = 1; t < p.size(); ++t) {
      EXPECT_LE(std::abs(p[t].first - p[t - 1].first) + std::abs(p[t].second - p[t - 1].second), 1);
    }
    longest = std::max(longest, p.size());
    paths.push_back(std::move(p));
  }
  const auto at = [&](size_t i, size_t t) { return paths[i][std::min(t, paths[i].size() - 1)]; };
  for (size_t t = 0; t < longest; ++t) {
    std::set<Cell> cells;
    for (size_t i = 0; i < paths.size(); ++i) {
      EXPECT_TRUE(cells.insert(at(i, t)).second) << "two robots on one cell at t=" << t;
      for (size_t j = i + 1; j < paths.size() && t + 1 < longest; ++j) {
        EXPECT_FALSE(at(i, t) == at(j, t + 1) && at(j, t) == at(i, t + 1) &&
                     at(i, t) != at(i, t + 1))
            << "robots " << i << " and " << j << " swap at t=" << t;
      }
    }
  }
}

TEST_F(CliTest, PlanWritesAValidJointPlanForCbsPibtAndLacam) {
  for (const char* method : {"cbs", "pibt", "lacam"}) {
    SCOPED_TRACE(method);
    const std::string out = path(std::string(method) + ".json");
    const RunResult r = run({"plan", "--method", method, "--map", kMap, "--scen", kScen, "--agents",
                             "25", "--out", out, "--time-limit", "60"});
    ASSERT_EQ(r.status, 0) << r.output;
    expect_valid_plan_json(parse_json(slurp(out)), method, 25);
  }
}

// `plan --episode K` is episode K of `eval` with the same flags: the same
// task, simulator tie-breakers and method seed, so the same outcome.
TEST_F(CliTest, PlanOfAnEpisodeIsThatEpisodeOfEval) {
  const std::vector<std::string> flags{"--method", "pibt",     "--map", kMap,     "--scen",
                                       kScen,      "--agents", "60",    "--seed", "4"};
  std::vector<std::string> eval{"eval", "--episodes", "3"};
  eval.insert(eval.end(), flags.begin(), flags.end());
  const RunResult e = run(eval);
  ASSERT_EQ(e.status, 0) << e.output;
  std::set<std::string> outcomes;
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE(k);
    std::smatch m;
    const std::regex line("pibt episode " + std::to_string(k) +
                          "/3: success [0-9.]+% \\((\\d+)/60\\), makespan (\\d+)");
    ASSERT_TRUE(std::regex_search(e.output, m, line)) << e.output;
    const std::string out = path("episode" + std::to_string(k) + ".json");
    std::vector<std::string> plan{"plan", "--episode", std::to_string(k), "--out", out};
    plan.insert(plan.end(), flags.begin(), flags.end());
    const RunResult p = run(plan);
    ASSERT_EQ(p.status, 0) << p.output;
    const gp::test::Json j = parse_json(slurp(out));
    EXPECT_EQ(j["episode"].number, k);
    EXPECT_EQ(j["metrics"]["arrived"].number, std::stoi(m[1]));
    EXPECT_EQ(j["metrics"]["makespan"].number, std::stoi(m[2]));
    outcomes.insert(m[2].str() + "/" + std::to_string(j["metrics"]["sum_of_costs"].number));
  }
  EXPECT_GT(outcomes.size(), 1u) << "the episodes should differ";

  std::vector<std::string> zero{"plan", "--episode", "0", "--out", path("zero.json")};
  zero.insert(zero.end(), flags.begin(), flags.end());
  const RunResult z = run(zero);
  EXPECT_EQ(z.status, 2) << z.output;
  EXPECT_TRUE(contains(z.output, "--episode")) << z.output;
  EXPECT_FALSE(fs::exists(path("zero.json")));

  // Lifelong goals: a later episode's draws depend on the steps before it.
  const std::string lifelong = (kSourceDir / "configs/lifelong/robot-runners-maze40.textproto");
  const RunResult later = run({"render", "--method", "pibt", "--config", lifelong, "--episode", "2",
                               "--max-steps", "5", "--out", path("later.svg")});
  EXPECT_EQ(later.status, 2) << later.output;
  EXPECT_TRUE(contains(later.output, "--episode") && contains(later.output, "lifelong"))
      << later.output;
  EXPECT_FALSE(fs::exists(path("later.svg")));
  const RunResult first = run({"render", "--method", "pibt", "--config", lifelong, "--max-steps",
                               "5", "--out", path("first.svg")});
  EXPECT_EQ(first.status, 0) << first.output;
}

TEST_F(CliTest, RenderDrawsAnEpisodeAsAWellFormedAnimatedSvg) {
  const std::string out = path("episode.svg");
  const RunResult r = run({"render", "--method", "pibt", "--map", kMap, "--scen", kScen, "--agents",
                           "40", "--max-steps", "80", "--seed", "3", "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const gp::test::Json svg = gp::test::svg_summary(out);
  EXPECT_EQ(svg["root"].string, "{http://www.w3.org/2000/svg}svg");
  // One moving element per robot, each robot once, and its goal.
  EXPECT_EQ(svg["robots"].number, 40);
  EXPECT_EQ(svg["moving_robots"].number, 40);
  ASSERT_EQ(svg["robot_ids"].array.size(), 40u);
  for (int i = 0; i < 40; ++i) EXPECT_EQ(svg["robot_ids"].array[i].number, i);
  EXPECT_EQ(svg["goals"].number, 40);
  EXPECT_GT(svg["trails"].number, 0);
  EXPECT_TRUE(svg["animation_problems"].array.empty()) << svg["animation_problems"].array[0].string;
  EXPECT_EQ(svg["durations"].array.size(), 1u) << "every animation loops together";
  // A status line per frame; the printed summary agrees with the last one.
  const auto& lines = svg["status_lines"].array;
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().string.rfind("step 0/", 0), 0u) << lines.front().string;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex("(\\d+)/40 arrived, makespan (\\d+)")))
      << r.output;
  EXPECT_EQ(lines.size(), static_cast<size_t>(std::stoi(m[2]) + 1)) << r.output;
  EXPECT_TRUE(contains(lines.back().string, m[1].str() + "/40 arrived")) << lines.back().string;

  // A still frame has no animation.
  const std::string still = path("still.svg");
  const RunResult s =
      run({"render", "--method", "pibt", "--map", kMap, "--scen", kScen, "--agents", "40",
           "--max-steps", "80", "--seed", "3", "--frame", "10", "--out", still});
  ASSERT_EQ(s.status, 0) << s.output;
  const gp::test::Json st = gp::test::svg_summary(still);
  EXPECT_EQ(st["robots"].number, 40);
  EXPECT_EQ(st["animations"].number, 0);
  ASSERT_EQ(st["status_lines"].array.size(), 1u);
  EXPECT_EQ(st["status_lines"].array[0].string.rfind("step 10/", 0), 0u);
}

TEST_F(CliTest, RenderRejectsBadInputAndWritesNothing) {
  const std::string out = path("x.svg");
  const std::vector<std::string> base{"render",   "--method", "random",      "--map", kMap,
                                      "--agents", "5",        "--max-steps", "20"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args);
  };
  const RunResult past = with({"--frame", "21", "--out", out});
  EXPECT_EQ(past.status, 2) << past.output;
  EXPECT_TRUE(contains(past.output, "--frame")) << past.output;
  const RunResult step = with({"--step-seconds", "0", "--out", out});
  EXPECT_EQ(step.status, 2) << step.output;
  const RunResult method =
      run({"render", "--method", "oracle", "--map", kMap, "--agents", "5", "--out", out});
  EXPECT_EQ(method.status, 2) << method.output;
  const RunResult no_policy =
      run({"render", "--method", "graphprox", "--policy", path("missing.pt"), "--map", kMap,
           "--agents", "5", "--out", out});
  EXPECT_EQ(no_policy.status, 2) << no_policy.output;
  EXPECT_TRUE(contains(no_policy.output, "missing.pt")) << no_policy.output;
  EXPECT_FALSE(fs::exists(out));
  const RunResult folder = with({"--out", path("missing/x.svg")});
  EXPECT_EQ(folder.status, 2) << folder.output;
  EXPECT_TRUE(contains(folder.output, "missing/x.svg")) << folder.output;
}

TEST_F(CliTest, PlanRejectsBadInput) {
  const RunResult no_out = run({"plan", "--method", "cbs", "--map", kMap, "--agents", "5"});
  EXPECT_EQ(no_out.status, 2) << no_out.output;
  const RunResult bad_method =
      run({"plan", "--method", "oracle", "--map", kMap, "--agents", "5", "--out", path("x.json")});
  EXPECT_EQ(bad_method.status, 2) << bad_method.output;
  EXPECT_TRUE(contains(bad_method.output, "oracle")) << bad_method.output;
  const std::string broken = write("broken.map", "type octile\nheight 2\nwidth 2\nmap\n..\n.x\n");
  const RunResult bad_map =
      run({"plan", "--method", "pibt", "--map", broken, "--agents", "1", "--out", path("y.json")});
  EXPECT_EQ(bad_map.status, 2) << bad_map.output;
  EXPECT_TRUE(contains(bad_map.output, broken + ":6:")) << bad_map.output;
  // Nowhere to write: refused before the search, naming the path.
  const std::string nowhere = path("missing-dir/plan.json");
  const RunResult bad_out =
      run({"plan", "--method", "pibt", "--map", kMap, "--agents", "5", "--out", nowhere});
  EXPECT_EQ(bad_out.status, 2) << bad_out.output;
  EXPECT_TRUE(contains(bad_out.output, nowhere)) << bad_out.output;
}

// Progress goes to stderr, one line per finished episode off a terminal, and
// changes neither stdout nor the JSON; --quiet and --log-level warn silence it.
TEST_F(CliTest, EvalAndPlanShowProgressOnStderrOnly) {
  const std::vector<std::string> eval{
      "eval",       "--method", "random,greedy", "--map", kMap, "--agents", "5",
      "--episodes", "3",        "--max-steps",   "30"};
  auto split = [&](std::vector<std::string> args, const std::string& name) {
    args.insert(args.begin(), kBinary);
    std::string cmd;
    for (const std::string& a : args) cmd += gp::test::shell_quote(a) + " ";
    const std::string err = path(name + ".err");
    const RunResult r = gp::test::run_command({"/bin/sh", "-c", cmd + "2>" + err}, false);
    return std::make_pair(r, slurp(err));
  };
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = eval;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const auto [shown, shown_err] = split(with({"--json", path("a.json")}), "shown");
  ASSERT_EQ(shown.status, 0) << shown.output << shown_err;
  const auto [quiet, quiet_err] = split(with({"--json", path("b.json"), "--quiet"}), "quiet");
  ASSERT_EQ(quiet.status, 0) << quiet.output << quiet_err;
  // stdout is the same but for the timing columns (decision ms, solve s),
  // found by their titles in the header row.
  auto untimed = [](const std::string& out) {
    std::istringstream in(out);
    std::string result;
    std::vector<bool> timed;
    for (std::string l; std::getline(in, l);) {
      if (l.rfind("|", 0) != 0) {
        result += l + "\n";
        continue;
      }
      std::vector<std::string> cells;
      std::istringstream row(l);
      for (std::string c; std::getline(row, c, '|');) {
        c.erase(0, c.find_first_not_of(' '));
        c.erase(c.find_last_not_of(' ') + 1);
        cells.push_back(c);
      }
      if (timed.empty()) {
        for (const std::string& c : cells) timed.push_back(c == "decision ms" || c == "solve s");
      }
      for (size_t i = 0; i < cells.size(); ++i)
        if (i >= timed.size() || !timed[i]) result += cells[i] + "|";
      result += "\n";
    }
    return result;
  };
  EXPECT_EQ(untimed(shown.output), untimed(quiet.output));
  EXPECT_NE(untimed(shown.output).find("random|"), std::string::npos) << shown.output;
  const std::regex line(
      "eval: (random|greedy) episode (\\d)/3: success [\\d.]+% \\(\\d/5\\), "
      "makespan \\d+, [\\d.]+ s");
  std::vector<std::string> seen;
  for (auto it = std::sregex_iterator(shown_err.begin(), shown_err.end(), line);
       it != std::sregex_iterator(); ++it)
    seen.push_back((*it)[1].str() + (*it)[2].str());
  EXPECT_EQ(seen, (std::vector<std::string>{"random1", "random2", "random3", "greedy1", "greedy2",
                                            "greedy3"}))
      << shown_err;
  EXPECT_EQ(quiet_err.find(" episode 1/"), std::string::npos) << quiet_err;
  // The JSON is the same but for the time-dependent fields.
  auto without_times = [](std::string j) {
    return std::regex_replace(
        j, std::regex("\"(decision_ms|solve_s|generated_utc)\": (\\{[^}]*\\}|\"[^\"]*\")"), "");
  };
  EXPECT_EQ(without_times(slurp(path("a.json"))), without_times(slurp(path("b.json"))));

  const auto [warn, warn_err] = split({"--log-level", "warn", "plan", "--method", "greedy", "--map",
                                       kMap, "--agents", "5", "--out", path("p.json")},
                                      "warn");
  ASSERT_EQ(warn.status, 0) << warn.output << warn_err;
  EXPECT_EQ(warn_err.find(" episode 1/"), std::string::npos) << warn_err;
  const auto [plan, plan_err] =
      split({"plan", "--method", "greedy", "--map", kMap, "--agents", "5", "--out", path("q.json")},
            "plan");
  ASSERT_EQ(plan.status, 0) << plan.output << plan_err;
  EXPECT_TRUE(std::regex_search(plan_err, std::regex("plan: greedy episode 1/1: success")))
      << plan_err;
  const std::regex solve_time("solve [\\d.]+ s");
  EXPECT_EQ(std::regex_replace(plan.output, solve_time, ""),
            std::regex_replace(warn.output, solve_time, ""));
}

TEST_F(CliTest, EvalRunsEveryBaselineAndPlannersCollideNever) {
  const std::string out = path("baselines.json");
  const RunResult r = run({"eval", "--method", "random,greedy,pibt,cbs", "--config",
                           std::string(GRAPHPROX_SOURCE_DIR) + "/configs/warehouse40-30.textproto",
                           "--episodes", "3", "--time-limit", "60", "--json", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = parse_json(slurp(out));
  for (const char* m : {"random", "greedy", "pibt", "cbs"}) {
    ASSERT_TRUE(j["methods"].has(m)) << m;
    for (const char* key : kStatKeys) expect_mean_std(j["methods"][m], key);
  }
  EXPECT_EQ(j["methods"]["cbs"]["collisions"]["mean"].number, 0.0);
  EXPECT_EQ(j["methods"]["pibt"]["collisions"]["mean"].number, 0.0);
  EXPECT_EQ(j["methods"]["cbs"]["success_rate"]["mean"].number, 100.0);
  // CBS is optimal: its mean sum of costs is never above PIBT's on the same tasks.
  EXPECT_LE(j["methods"]["cbs"]["sum_of_costs"]["mean"].number,
            j["methods"]["pibt"]["sum_of_costs"]["mean"].number);
}

// A stage's "in all" figures follow its earlier stages by the policy each
// started from, also when the folder that held it was renamed (a default
// replaced by the next stage) or its run folder is gone.
TEST_F(CliTest, ReportCountsEveryStageOfAPolicyWhoseFoldersMoved) {
  const auto summary = [](int version, int steps, int wall, const std::string& init) {
    return "{\"run_id\": \"r\", \"model\": \"graphprox\", \"end\": \"done\", \"policy_version\": " +
           std::to_string(version) + ", \"updates\": 1, \"env_steps\": " + std::to_string(steps) +
           ", \"wall_s\": " + std::to_string(wall) +
           ", \"episodes\": 1, \"rolling_success_rate\": 90, \"rolling_all_success_rate\": 50, "
           "\"machine\": \"m\"" +
           init + "}";
  };
  const auto init = [](const std::string& path, int version, int steps, int wall) {
    return ", \"init_policy\": {\"path\": \"" + path +
           "\", \"version\": " + std::to_string(version) +
           ", \"env_steps\": " + std::to_string(steps) + ", \"wall_s\": " + std::to_string(wall) +
           "}";
  };
  // first: a first stage; old: started from it by a run folder that is gone;
  // current: started from `old` when `old` was the folder it now occupies.
  write("first/summary.json", summary(10, 1000, 60, ""));
  write("old/summary.json",
        summary(20, 2000, 120, init(path("runs/gone/policy.pt"), 10, 1000, 60)));
  write("current/summary.json",
        summary(30, 3000, 180, init(path("current/policy.pt"), 20, 2000, 120)));
  eval_movingai(1, "eval.json");
  const std::string page = path("RESULTS.md");
  const RunResult r = run({"report", "--section", "S=" + path("eval.json"), "--policy",
                           "current=" + path("current"), "--policy", "old=" + path("old"),
                           "--policy", "first=" + path("first"), "--out", page});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string results = slurp(page);
  EXPECT_TRUE(contains(results, "in all, over 3 stages, 6000 environment steps, 6.0 min"))
      << results;
  EXPECT_TRUE(contains(results, "in all, over 2 stages, 3000 environment steps, 3.0 min"))
      << results;
}

TEST_F(CliTest, BenchSimPrintsJson) {
  const RunResult r = run({"bench", "sim", "--seconds", "0.1", "--json"}, /*with_stderr=*/false);
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = parse_json(r.output);
  ASSERT_TRUE(j.has("agent_steps_per_s")) << r.output;
  EXPECT_EQ(j["agent_steps_per_s"].type, Json::Type::kNumber) << r.output;
}

// Two real processes on loopback (a unique run id, so a unique partition).
TEST_F(CliTest, BenchTransportPrintsJson) {
  const RunResult r =
      run({"bench", "transport", "--seconds", "0.1", "--json"}, /*with_stderr=*/false);
  ASSERT_EQ(r.status, 0) << r.output;
  const Json j = parse_json(r.output);
  ASSERT_TRUE(j.has("cases")) << r.output;
  ASSERT_EQ(j["cases"].array.size(), 3u) << r.output;
  for (const Json& c : j["cases"].array) {
    EXPECT_EQ(c["samples_per_s"].type, Json::Type::kNumber) << r.output;
    EXPECT_EQ(c["mb_per_s"].type, Json::Type::kNumber) << r.output;
    EXPECT_EQ(c["received"].number, c["samples"].number) << r.output;
  }
}

}  // namespace
