// `graphprox plan` against the independent checker deploy/check_plan.py: for
// a solved CBS instance, a LaCAM and a prioritised plan, a CBS timeout, a
// PIBT run and a failed rollout, the checker finds every move legal and no
// conflicts, and the numbers it recomputes from the paths and the step limit
// alone are those of `graphprox eval --episodes 1` on the same instance and
// seed, and those plan prints.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "json_reader.h"
#include "run_command.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using gp::test::Json;
using gp::test::parse_json;
using gp::test::RunResult;
using gp::test::slurp;

const std::string kBinary = std::string(GRAPHPROX_BIN_DIR) + "/graphprox";
const std::string kChecker = std::string(GRAPHPROX_SOURCE_DIR) + "/deploy/check_plan.py";
const fs::path kDataDir = GRAPHPROX_DATA_DIR;
const std::string kMap = (kDataDir / "warehouse-10-20-10-2-1.map").string();
const std::string kScen = (kDataDir / "warehouse-10-20-10-2-1-random-1.scen").string();
const std::string kRandomMap = (kDataDir / "random-32-32-20.map").string();

RunResult graphprox(std::vector<std::string> args, bool with_stderr = true) {
  args.insert(args.begin(), kBinary);
  return gp::test::run_command(args, with_stderr);
}

RunResult checker(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/usr/bin/python3", kChecker};
  argv.insert(argv.end(), args.begin(), args.end());
  return gp::test::run_command(argv, /*with_stderr=*/false);
}

class PlanCheckTest : public gp::test::TempDirTest {
 protected:
  struct Outcome {
    Json plan;     // the plan JSON
    Json checked;  // what the checker recomputed
  };

  // Runs plan, eval --episodes 1 and the checker on one instance and checks
  // that all three agree.
  Outcome run_all(const std::string& method, const std::vector<std::string>& instance) {
    const std::string plan_out = path(method + "-plan.json");
    const std::string eval_out = path(method + "-eval.json");
    std::vector<std::string> plan_args{"plan", "--method", method, "--out", plan_out};
    plan_args.insert(plan_args.end(), instance.begin(), instance.end());
    const RunResult plan = graphprox(plan_args, /*with_stderr=*/false);
    EXPECT_EQ(plan.status, 0) << plan.output;
    std::vector<std::string> eval_args{"eval", "--method", method,  "--episodes",
                                       "1",    "--json",   eval_out};
    eval_args.insert(eval_args.end(), instance.begin(), instance.end());
    const RunResult eval = graphprox(eval_args);
    EXPECT_EQ(eval.status, 0) << eval.output;

    const RunResult check = checker({plan_out, "--map", instance[1], "--eval", eval_out, "--json"});
    EXPECT_EQ(check.status, 0) << "checker disagrees:\n" << check.output;
    Outcome o{parse_json(slurp(plan_out)), parse_json(check.output)};

    // The checker's numbers are eval's...
    const Json eval_json = parse_json(slurp(eval_out));
    const Json& e = eval_json["methods"][method];
    EXPECT_EQ(e["episodes"].number, 1);
    for (const char* key :
         {"success_rate", "all_success_rate", "makespan", "sum_of_costs", "avg_path_length"}) {
      SCOPED_TRACE(key);
      const Json& ours = o.checked[key];
      if (ours.type == Json::Type::kNull) {
        EXPECT_EQ(e[key]["mean"].type, Json::Type::kNull);
      } else {
        // The eval JSON prints 10 significant digits.
        EXPECT_NEAR(ours.number, e[key]["mean"].number, 1e-8 * std::abs(ours.number));
      }
    }
    // ... and those plan prints.
    std::smatch m;
    EXPECT_TRUE(std::regex_search(
        plan.output, m,
        std::regex(method + ": (\\d+)/(\\d+) arrived, makespan (\\d+), sum of costs (\\d+)")))
        << plan.output;
    if (m.size() == 5) {
      EXPECT_EQ(std::stoi(m[1]), o.checked["arrived"].number);
      EXPECT_EQ(std::stoi(m[2]), o.checked["robots"].number);
      EXPECT_EQ(std::stoi(m[3]), o.checked["makespan"].number);
      EXPECT_EQ(std::stoll(m[4]), o.checked["sum_of_costs"].number);
    }
    return o;
  }

  void SetUp() override {
    gp::test::TempDirTest::SetUp();
    ASSERT_TRUE(fs::exists(kBinary)) << kBinary << " was not built";
  }
};

TEST_F(PlanCheckTest, SolvedCbsInstance) {
  const Outcome o = run_all("cbs", {"--map", kMap, "--scen", kScen, "--agents", "15",
                                    "--time-limit", "60", "--seed", "2"});
  EXPECT_EQ(o.plan["version"].number, 2);
  EXPECT_TRUE(o.plan["finished"].boolean);
  EXPECT_TRUE(o.plan["planner_solved"].boolean);
  EXPECT_FALSE(o.plan["timed_out"].boolean);
  EXPECT_EQ(o.checked["arrived"].number, 15);
  EXPECT_EQ(o.checked["steps"].number, o.checked["makespan"].number);
  EXPECT_LT(o.checked["makespan"].number, o.plan["max_steps"].number);
}

// LaCAM where CBS gives up: 120 robots on the random map under the
// standard rule, checked by the independent checker (which reads the rule
// from the plan); and under the stay rule at 40.
TEST_F(PlanCheckTest, SolvedLacamInstanceAtADensityCbsCannotSolve) {
  const Outcome o = run_all("lacam", {"--map", kRandomMap, "--agents", "120", "--goal-rule",
                                      "standard", "--time-limit", "60", "--seed", "3"});
  EXPECT_EQ(o.plan["goal_rule"].string, "standard");
  EXPECT_TRUE(o.plan["finished"].boolean);
  EXPECT_TRUE(o.plan["planner_solved"].boolean);
  EXPECT_EQ(o.checked["arrived"].number, 120);
  const Outcome stay = run_all(
      "lacam", {"--map", kRandomMap, "--agents", "40", "--time-limit", "60", "--seed", "3"});
  EXPECT_EQ(stay.plan["goal_rule"].string, "stay");
  EXPECT_TRUE(stay.plan["finished"].boolean);
  EXPECT_EQ(stay.checked["arrived"].number, 40);
}

// Prioritised planning at 200 robots on the MovingAI warehouse: a plan the
// independent checker passes, every robot home.
TEST_F(PlanCheckTest, SolvedPrioritisedInstance) {
  const Outcome o = run_all("pp", {"--map", kMap, "--scen", kScen, "--agents", "200",
                                   "--time-limit", "60", "--seed", "2"});
  EXPECT_TRUE(o.plan["finished"].boolean);
  EXPECT_TRUE(o.plan["planner_solved"].boolean);
  EXPECT_EQ(o.checked["arrived"].number, 200);
}

TEST_F(PlanCheckTest, CbsTimeoutScoresEveryRobotAtTheStepLimit) {
  // 120 robots and a microsecond: the search gives up, the robots wait.
  const Outcome o = run_all("cbs", {"--map", kRandomMap, "--agents", "120", "--time-limit",
                                    "0.000001", "--max-steps", "60", "--seed", "3"});
  EXPECT_FALSE(o.plan["finished"].boolean);
  EXPECT_FALSE(o.plan["planner_solved"].boolean);
  EXPECT_TRUE(o.plan["timed_out"].boolean);
  EXPECT_EQ(o.plan["steps"].number, 60);
  EXPECT_EQ(o.checked["makespan"].number, 60);
  // Robots that start on their goal cost 0; every other one the step limit.
  const double arrived = o.checked["arrived"].number;
  EXPECT_EQ(o.checked["sum_of_costs"].number, (120 - arrived) * 60);
  for (const Json& a : o.plan["agents"].array) {
    if (a["arrival"].type == Json::Type::kNull) {
      EXPECT_EQ(a["path"].array.size(), 61u);
    }
  }
}

TEST_F(PlanCheckTest, PibtRun) {
  const Outcome o =
      run_all("pibt", {"--map", kMap, "--scen", kScen, "--agents", "60", "--seed", "4"});
  EXPECT_EQ(o.plan["planner_solved"].type, Json::Type::kNull);
  EXPECT_EQ(o.checked["robots"].number, 60);
}

TEST_F(PlanCheckTest, FailedRolloutKeepsEveryStep) {
  const Outcome o =
      run_all("random", {"--map", kMap, "--agents", "20", "--max-steps", "25", "--seed", "5"});
  EXPECT_FALSE(o.plan["finished"].boolean);
  EXPECT_EQ(o.plan["planner_solved"].type, Json::Type::kNull);
  EXPECT_EQ(o.checked["steps"].number, 25);
  EXPECT_EQ(o.checked["makespan"].number, 25);
  EXPECT_LT(o.checked["arrived"].number, 20);
}

// The checker is a real check: it refuses a plan whose paths break the rules
// or whose numbers do not follow from them.
TEST_F(PlanCheckTest, CheckerRefusesTamperedPlans) {
  const std::string plan_out = path("pibt.json");
  ASSERT_EQ(graphprox({"plan", "--method", "pibt", "--map", kMap, "--scen", kScen, "--agents", "10",
                       "--out", plan_out})
                .status,
            0);
  const std::string text = slurp(plan_out);
  ASSERT_EQ(checker({plan_out, "--map", kMap}).status, 0);

  // A wrong sum of costs.
  const std::regex soc("\"sum_of_costs\":(\\d+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(text, m, soc));
  const std::string wrong_soc = write(
      "soc.json",
      std::regex_replace(text, soc, "\"sum_of_costs\":" + std::to_string(std::stoll(m[1]) + 1)));
  RunResult r = checker({wrong_soc, "--map", kMap});
  EXPECT_EQ(r.status, 1) << r.output;

  // A robot that teleports: robot 0's start moved to robot 1's goal.
  const Json plan = parse_json(text);
  const Json& start = plan["agents"].array[0]["path"].array[0];
  const std::string first_cell = "[[" + std::to_string(static_cast<int>(start.array[0].number)) +
                                 "," + std::to_string(static_cast<int>(start.array[1].number)) +
                                 "],";
  const size_t at = text.find(first_cell);
  ASSERT_NE(at, std::string::npos);
  std::string jumped = text;
  jumped.replace(at, first_cell.size(), first_cell + "[0,0],");
  r = checker({write("jump.json", jumped), "--map", kMap});
  EXPECT_EQ(r.status, 1) << r.output;

  // An unreadable map.
  r = checker({plan_out, "--map", path("missing.map")});
  EXPECT_EQ(r.status, 2) << r.output;
}

}  // namespace
