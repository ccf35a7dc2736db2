// Run configuration loading: good configs (generated warehouse, MovingAI
// files), every shipped config, and bad configs that must name file, line and
// field.

#include "config/run_config.h"

#include <gtest/gtest.h>

#include <stdlib.h>
#include "test_support.h"
#include "warehouse/floor_families.h"

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "util/input_error.h"

namespace gp {
namespace {

namespace fs = std::filesystem;

const fs::path kDataDir = GRAPHPROX_DATA_DIR;
const fs::path kSourceDir = GRAPHPROX_SOURCE_DIR;
const std::string kWarehouseMap = (kDataDir / "warehouse-10-20-10-2-1.map").string();
const std::string kWarehouseScen = (kDataDir / "warehouse-10-20-10-2-1-random-1.scen").string();
const std::string kRandomMap = (kDataDir / "random-32-32-20.map").string();
const std::string kRandomScen = (kDataDir / "random-32-32-20-random-1.scen").string();

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// The message must start with "<file>:<line>: " (or "<file>: " for line 0;
// a syntax error has "<file>:<line>:<column>: ") and contain every one of `parts`.
void expect_error_at(const InputError& e, const std::string& file, int line,
                     const std::vector<std::string>& parts) {
  const std::string what = e.what();
  std::string prefix = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
  if (e.column() > 0) prefix.insert(prefix.size() - 2, ":" + std::to_string(e.column()));
  EXPECT_EQ(what.rfind(prefix, 0), 0u)
      << "message '" << what << "' should start with '" << prefix << "'";
  EXPECT_EQ(e.file(), file) << what;
  EXPECT_EQ(e.line(), line) << what;
  for (const std::string& p : parts) {
    EXPECT_NE(what.find(p), std::string::npos)
        << "message '" << what << "' should mention '" << p << "'";
  }
}

class RunConfigTest : public test::TempDirTest {
 protected:
  // Writes `text` as a config and expects load_run_config to reject it.
  void expect_bad_config(const std::string& text, int line, const std::vector<std::string>& parts) {
    const std::string path = write("bad.textproto", text);
    expect_error_at(test::expect_input_error([&] { load_run_config(path); }), path, line, parts);
  }
};

// A small 40x40 generated warehouse; its robots line is line 4.
std::string warehouse_config(const std::string& robots_line) {
  return "# test config\n"
         "run_id: \"unit-test\"\n"
         "map { warehouse { width: 40 height: 40 } }\n" +
         robots_line + "\n";
}

// ---------------------------------------------------------------- good configs

TEST_F(RunConfigTest, GoodWarehouseConfig) {
  const std::string path = write("good.textproto",
                                 "# The paper's floor.\n"
                                 "run_id: \"wh-40_30\"\n"
                                 "map {\n"
                                 "  warehouse { width: 40 height: 40 aisle_width: 2 }\n"
                                 "}\n"
                                 "tasks { random {} }\n"
                                 "robots: 30\n"
                                 "sim { max_steps: 250 lifelong_goals: true reward { goal: 2.5 "
                                 "progress: 0.1 progress_around_parked: true wall: -1 } }\n"
                                 "eval { episodes: 7 seed: 9 }\n"
                                 "seed: 123\n");
  const RunSetup s = load_run_config(path);
  EXPECT_EQ(s.config_path, path);
  EXPECT_EQ(s.run_id, "wh-40_30");
  ASSERT_NE(s.map, nullptr);
  EXPECT_EQ(s.map->width(), 40);
  EXPECT_EQ(s.map->height(), 40);
  EXPECT_GT(s.map->num_nodes(), 30);
  EXPECT_FALSE(s.scenario.has_value());
  EXPECT_EQ(s.robots, 30);
  EXPECT_EQ(s.sim.max_steps, 250);
  EXPECT_TRUE(s.sim.lifelong_goals);
  EXPECT_FLOAT_EQ(s.sim.reward.goal, 2.5f);
  EXPECT_FLOAT_EQ(s.sim.reward.progress, 0.1f);
  EXPECT_TRUE(s.sim.reward.progress_around_parked);
  EXPECT_FLOAT_EQ(s.sim.reward.wall, -1.0f);
  EXPECT_FLOAT_EQ(s.sim.reward.step, SimConfig{}.reward.step);  // untouched default
  EXPECT_EQ(s.eval_episodes, 7);
  EXPECT_EQ(s.eval_seed, 9u);
  EXPECT_EQ(s.seed, 123u);

  auto tasks = s.make_tasks(1);
  ASSERT_NE(tasks, nullptr);
  EXPECT_EQ(tasks->num_robots(), 30);
  Task t;
  tasks->make(0, t);
  ASSERT_EQ(t.num_robots(), 30);
  EXPECT_EQ(std::set<int32_t>(t.starts.begin(), t.starts.end()).size(), 30u);
  EXPECT_EQ(std::set<int32_t>(t.goals.begin(), t.goals.end()).size(), 30u);
}

TEST_F(RunConfigTest, DefaultsWhenOptionalFieldsAreLeftOut) {
  const RunSetup s = parse_run_config(warehouse_config("robots: 5"), "inline.textproto");
  EXPECT_EQ(s.run_id, "unit-test");
  EXPECT_EQ(s.robots, 5);
  EXPECT_EQ(s.sim.max_steps, SimConfig{}.max_steps);
  EXPECT_FALSE(s.sim.lifelong_goals);
  EXPECT_EQ(s.eval_episodes, 100);
  EXPECT_EQ(s.eval_seed, 1u);

  const RunSetup no_id = parse_run_config("map { warehouse { width: 20 height: 20 } }\nrobots: 3\n",
                                          "inline.textproto");
  EXPECT_EQ(no_id.run_id, "graphprox");
}

TEST_F(RunConfigTest, TheStandardGoalRuleIsForEvaluationNotTraining) {
  const std::string path = write("standard.textproto", warehouse_config("robots: 5") +
                                                           "sim {\n  goal_rule: \"standard\"\n}\n");
  EXPECT_EQ(load_run_config(path).sim.goal_rule, GoalRule::kStandard);
  EXPECT_EQ(parse_run_config(warehouse_config("robots: 5"), "inline").sim.goal_rule,
            GoalRule::kStay);
  expect_error_at(test::expect_input_error([&] { load_training_config(path); }), path, 6,
                  {"sim.goal_rule", "training", "\"standard\""});
}

TEST_F(RunConfigTest, GoodMovingAiConfigWithAbsolutePaths) {
  const std::string path = write("movingai.textproto", "map { file: " + quoted(kWarehouseMap) +
                                                           " }\n"
                                                           "tasks { scenario { file: " +
                                                           quoted(kWarehouseScen) +
                                                           " } }\n"
                                                           "robots: 100\n");
  const RunSetup s = load_run_config(path);
  ASSERT_NE(s.map, nullptr);
  EXPECT_EQ(s.map->width(), 161);
  EXPECT_EQ(s.map->height(), 63);
  EXPECT_EQ(s.map->num_nodes(), 5699);
  EXPECT_EQ(s.map_source, kWarehouseMap);
  ASSERT_TRUE(s.scenario.has_value());
  EXPECT_EQ(s.scenario->entries.size(), 1000u);
  EXPECT_EQ(s.robots, 100);
  EXPECT_EQ(max_robots(s), 1000);

  auto tasks = s.make_tasks(1);
  Task t;
  tasks->make(0, t);  // episode 0: the first 100 rows
  ASSERT_EQ(t.num_robots(), 100);
  const ScenarioEntry& first = s.scenario->entries.front();
  EXPECT_EQ(t.starts[0], s.map->node_at(first.start_x, first.start_y));
  EXPECT_EQ(t.goals[0], s.map->node_at(first.goal_x, first.goal_y));
}

TEST_F(RunConfigTest, MapPathsAreRelativeToTheConfigFile) {
  fs::create_directories(dir_ / "maps");
  fs::copy_file(kRandomMap, dir_ / "maps" / "random-32-32-20.map");
  fs::copy_file(kRandomScen, dir_ / "maps" / "random-32-32-20-random-1.scen");
  const std::string path =
      write("configs/rel.textproto",
            "map { file: \"../maps/random-32-32-20.map\" }\n"
            "tasks { scenario { file: \"../maps/random-32-32-20-random-1.scen\" } }\n"
            "robots: 20\n");
  // Load from a working folder where the relative paths would not resolve.
  const fs::path cwd = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  RunSetup s;
  EXPECT_NO_THROW(s = load_run_config(path));
  fs::current_path(cwd);
  ASSERT_NE(s.map, nullptr);
  EXPECT_EQ(s.map->width(), 32);
  EXPECT_EQ(s.map->num_nodes(), 819);
  EXPECT_EQ(fs::path(s.map_source), (dir_ / "maps" / "random-32-32-20.map").lexically_normal());
  ASSERT_TRUE(s.scenario.has_value());
  EXPECT_EQ(s.scenario->entries.size(), 409u);
  EXPECT_EQ(s.robots, 20);
}

TEST(RunConfigShipped, EveryConfigInTheRepositoryLoads) {
  const fs::path configs = kSourceDir / "configs";
  ASSERT_TRUE(fs::is_directory(configs)) << configs;
  int loaded = 0;
  for (const auto& entry : fs::directory_iterator(configs)) {
    if (entry.path().extension() != ".textproto") continue;
    SCOPED_TRACE(entry.path().string());
    RunSetup s;
    ASSERT_NO_THROW(s = load_run_config(entry.path().string()));
    ASSERT_NE(s.map, nullptr);
    EXPECT_GE(s.robots, 1);
    EXPECT_LE(s.robots, max_robots(s));
    EXPECT_GE(s.sim.max_steps, 1);
    EXPECT_GE(s.eval_episodes, 1);
    Task t;
    s.make_tasks(s.eval_seed)->make(0, t);
    EXPECT_EQ(t.num_robots(), s.robots);
    ++loaded;
  }
  EXPECT_GT(loaded, 0) << "no .textproto files in " << configs;
}

TEST(RunConfigFromFiles, ScenarioNamesItsMap) {
  const RunSetup s = setup_from_files("", kRandomScen, 10);
  ASSERT_NE(s.map, nullptr);
  EXPECT_EQ(s.map->width(), 32);
  EXPECT_EQ(s.robots, 10);
  ASSERT_TRUE(s.scenario.has_value());
  EXPECT_TRUE(s.config_path.empty());
}

TEST(RunConfigFromFiles, AgentsAreChecked) {
  expect_error_at(test::expect_input_error([] { setup_from_files(kRandomMap, kRandomScen, 410); }),
                  "--agents", 0, {"robots: 410 robots", "409 rows"});
  expect_error_at(test::expect_input_error([] { setup_from_files(kRandomMap, "", 0); }), "--agents",
                  0, {"at least 1"});
}

TEST(RunConfigFromFiles, SetRobotsOverridesAndRechecks) {
  RunSetup s = parse_run_config(warehouse_config("robots: 5"), "inline.textproto");
  set_robots(s, 50, "--agents", 0);
  EXPECT_EQ(s.robots, 50);
  expect_error_at(test::expect_input_error([&] { set_robots(s, 100000, "--agents", 0); }),
                  "--agents", 0, {"robots: 100000 robots", "usable free cells"});
  EXPECT_EQ(s.robots, 50);
}

TEST_F(RunConfigTest, ModelDefaultsToGraphProx) {
  const RunSetup s = parse_run_config(warehouse_config("robots: 5"), "inline.textproto");
  EXPECT_EQ(s.model.kind, ModelKind::kGraphProx);
  EXPECT_EQ(s.model.graphprox, GraphProxConfig{});
  EXPECT_FALSE(s.model.features.direction_channels);
  EXPECT_EQ(s.model.features.max_distance, 0);
  // A section without a kind is graphprox too.
  const RunSetup empty =
      parse_run_config(warehouse_config("robots: 5") + "model { }\n", "inline.textproto");
  EXPECT_EQ(empty.model, s.model);
  const RunSetup features = parse_run_config(
      warehouse_config("robots: 5") + "model { features { direction_channels: true } }\n",
      "inline.textproto");
  EXPECT_EQ(features.model.kind, ModelKind::kGraphProx);
  EXPECT_EQ(features.model.graphprox.node_channels, kNumBaseNodeChannels + kNumDirectionChannels);
}

TEST_F(RunConfigTest, GraphProxModelSection) {
  const RunSetup s =
      parse_run_config(warehouse_config("robots: 5") +
                           "model {\n"
                           "  graphprox { layers: 4 width: 16 update: \"gru\" critic: \"team\" }\n"
                           "  features { direction_channels: true max_distance: 80 }\n"
                           "}\n",
                       "inline.textproto");
  ASSERT_EQ(s.model.kind, ModelKind::kGraphProx);
  EXPECT_EQ(s.model.graphprox.layers, 4);
  EXPECT_EQ(s.model.graphprox.width, 16);
  EXPECT_EQ(s.model.graphprox.update, MessageUpdate::kGru);
  EXPECT_EQ(s.model.graphprox.critic, CriticKind::kTeam);
  EXPECT_EQ(s.model.graphprox.hidden, GraphProxConfig{}.hidden);  // untouched default
  EXPECT_EQ(s.model.graphprox.node_channels, kNumBaseNodeChannels + kNumDirectionChannels);
  EXPECT_TRUE(s.model.features.direction_channels);
  EXPECT_EQ(s.model.features.max_distance, 80);
  EXPECT_EQ(s.model.graphprox.intent_rounds, 0);
  const RunSetup intents =
      parse_run_config(warehouse_config("robots: 5") +
                           "model { graphprox { intent_rounds: 2 } features { priority: true } }\n",
                       "inline.textproto");
  EXPECT_EQ(intents.model.graphprox.intent_rounds, 2);
}

TEST_F(RunConfigTest, MappoCnnModelSection) {
  const RunSetup s = parse_run_config(
      warehouse_config("robots: 5") +
          "model { mappo_cnn { window_radius: 4 channels: 16 conv_layers: 3 hidden: 128 } }\n",
      "inline.textproto");
  ASSERT_EQ(s.model.kind, ModelKind::kMappoCnn);
  EXPECT_EQ(s.model.mappo_cnn.window_radius, 4);
  EXPECT_EQ(s.model.mappo_cnn.channels, 16);
  EXPECT_EQ(s.model.mappo_cnn.conv_layers, 3);
  EXPECT_EQ(s.model.mappo_cnn.hidden, 128);
  EXPECT_EQ(s.model.mappo_cnn.critic_conv_layers, MappoCnnConfig{}.critic_conv_layers);
  EXPECT_EQ(s.model.mappo_cnn.node_channels, kNumBaseNodeChannels);

  const RunSetup defaults =
      parse_run_config(warehouse_config("robots: 5") + "model { mappo_cnn { } }\n", "x.textproto");
  EXPECT_EQ(defaults.model.kind, ModelKind::kMappoCnn);
  EXPECT_EQ(defaults.model.mappo_cnn, MappoCnnConfig{});
}

// ---------------------------------------------------------------- bad configs

TEST_F(RunConfigTest, UnknownField) {
  expect_bad_config(warehouse_config("robots: 3\nrobot_count: 4"), 5, {"robot_count"});
  expect_bad_config(
      "map {\n"
      "  warehouse { width: 40 height: 40 }\n"
      "  colour: \"red\"\n"
      "}\n"
      "robots: 3\n",
      3, {"colour"});
}

TEST_F(RunConfigTest, WrongTypeForRobots) {
  expect_bad_config(warehouse_config("robots: \"thirty\""), 4, {"robots"});
  expect_bad_config(warehouse_config("robots: 2.5"), 4, {"robots"});
  expect_bad_config(warehouse_config("robots: -3"), 4, {"robots"});
}

TEST_F(RunConfigTest, WrongTypeInsideOneLineBlocksNamesTheInnerField) {
  expect_bad_config(
      warehouse_config("robots: 3") + "sim { lifelong_goals: true max_steps: \"many\" }\n", 5,
      {"max_steps"});
  expect_bad_config("map { warehouse { width: 40 height: \"tall\" } }\nrobots: 3\n", 1, {"height"});
}

// Found by fuzz/fuzz_config: the field of a syntax error was looked up with
// std::regex, which took 226 s (ASan build) on a 16 KB line and overflowed the
// stack on a 200 KB one.
TEST_F(RunConfigTest, SyntaxErrorOnAVeryLongLine) {
  const std::string name(300000, 'a');
  expect_bad_config(warehouse_config("robots: 3") + name + " x\n", 5, {name.substr(0, 64)});
  expect_bad_config(warehouse_config("robots: 3") + name + ": x\n", 5, {name.substr(0, 64)});
  expect_bad_config(
      warehouse_config("robots: 3 sim { max_steps" + std::string(100000, ' ') + ": \"many\" }"), 4,
      {"max_steps"});
}

TEST_F(RunConfigTest, ZeroRobots) {
  expect_bad_config(warehouse_config("robots: 0"), 4, {"robots", "at least 1", "got 0"});
}

TEST_F(RunConfigTest, RobotsMissing) {
  expect_bad_config("run_id: \"x\"\nmap { warehouse { width: 40 height: 40 } }\n", 0,
                    {"robots", "required"});
}

TEST_F(RunConfigTest, MoreRobotsThanFreeCells) {
  expect_bad_config(warehouse_config("robots: 5000"), 4, {"robots", "5000", "usable free cells"});
  const std::string map = write("tiny.map", "type octile\nheight 2\nwidth 3\nmap\n...\n.@@\n");
  expect_bad_config(
      "map { file: \"tiny.map\" }\n"
      "\n"
      "robots: 5\n",
      3, {"robots: 5 robots", map, "has 4 usable free cells"});
}

TEST_F(RunConfigTest, MissingMapFile) {
  expect_bad_config(
      "run_id: \"x\"\n"
      "map { file: \"no-such.map\" }\n"
      "robots: 3\n",
      2, {"map.file", "no such file", (dir_ / "no-such.map").string()});
  expect_bad_config("map { file: \"\" }\nrobots: 3\n", 1, {"map.file", "empty"});
}

TEST_F(RunConfigTest, MissingScenarioFile) {
  expect_bad_config("map { file: " + quoted(kRandomMap) +
                        " }\n"
                        "tasks {\n"
                        "  scenario { file: \"nope.scen\" }\n"
                        "}\n"
                        "robots: 3\n",
                    3, {"tasks.scenario.file", "no such file"});
}

TEST_F(RunConfigTest, MapMissingEntirely) {
  expect_bad_config("run_id: \"x\"\nrobots: 3\n", 0, {"map", "required"});
  expect_bad_config("run_id: \"x\"\nmap { }\nrobots: 3\n", 2,
                    {"map", "give 'file'", "'floor { ... }'"});
}

TEST_F(RunConfigTest, BadModelSettings) {
  const std::string base = warehouse_config("robots: 3");  // 4 lines
  expect_bad_config(base + "model {\n  graphprox {\n    width: 0\n  }\n}\n", 7,
                    {"model.graphprox.width: must be in 1..4096, got 0"});
  expect_bad_config(base + "model { graphprox { hidden: 100000 } }\n", 5,
                    {"model.graphprox.hidden: must be in 1..4096, got 100000"});
  expect_bad_config(base + "model {\n  graphprox { update: \"lstm\" }\n}\n", 6,
                    {"model.graphprox.update", "lstm", "linear, gru"});
  expect_bad_config(base + "model {\n  graphprox { aggregation: \"max\" }\n}\n", 6,
                    {"model.graphprox.aggregation", "mean"});
  expect_bad_config(base + "model {\n  graphprox {\n    intent_rounds: 5\n  }\n}\n", 7,
                    {"model.graphprox.intent_rounds: must be in 0..4, got 5"});
  expect_bad_config(base + "model {\n  graphprox { intent_rounds: 1 }\n}\n", 6,
                    {"model.graphprox.intent_rounds", "needs features.priority"});
  expect_bad_config(base + "model {\n  graphprox { ranked_intents: true }\n}\n", 6,
                    {"model.graphprox.ranked_intents", "needs intent_rounds > 0"});
  expect_bad_config(base + "model {\n  graphprox { reserved_intents: true }\n}\n", 6,
                    {"model.graphprox.reserved_intents", "needs ranked_intents"});
  expect_bad_config(base + "model {\n  features { pibt_priority: true }\n}\n", 6,
                    {"model.features.pibt_priority", "needs features.priority"});
  expect_bad_config(base + "model {\n  features { priority: true hold_unsafe_goals: true }\n}\n", 6,
                    {"model.features.hold_unsafe_goals", "needs features.pibt_priority"});
  expect_bad_config(base +
                        "model {\n  features {\n    priority: true pibt_priority: true\n"
                        "    hold_patience: 8\n  }\n}\n",
                    8, {"model.features.hold_patience", "needs features.hold_unsafe_goals"});
  expect_bad_config(base + "model { features { hold_patience: 2000000 } }\n", 5,
                    {"model.features.hold_patience: must be in 0..1048576, got 2000000"});
  expect_bad_config(base +
                        "model {\n  features {\n    priority: true pibt_priority: true\n"
                        "    hold_protected_stall: 16\n  }\n}\n",
                    8, {"model.features.hold_protected_stall", "needs features.hold_unsafe_goals"});
  expect_bad_config(base +
                        "model {\n  features {\n    priority: true pibt_priority: true\n"
                        "    hold_unsafe_goals: true hold_release_in_the_way: true\n  }\n}\n",
                    8,
                    {"model.features.hold_release_in_the_way",
                     "needs features.hold_patience or features.hold_protected_stall"});
  expect_bad_config(base +
                        "model {\n  features {\n    priority: true pibt_priority: true\n"
                        "    hold_unsafe_goals: true hold_release_when_trapped: true\n  }\n}\n",
                    8,
                    {"model.features.hold_release_when_trapped",
                     "needs features.hold_patience or features.hold_protected_stall"});
  expect_bad_config(base +
                        "model {\n  features {\n    priority: true pibt_priority: true\n"
                        "    hold_joint_arrivals: true\n  }\n}\n",
                    8, {"model.features.hold_joint_arrivals", "needs features.hold_unsafe_goals"});
  expect_bad_config(base + "model { features { hold_protected_stall: 2000000 } }\n", 5,
                    {"model.features.hold_protected_stall: must be in 0..1048576, got 2000000"});
  expect_bad_config(base + "model {\n  mappo_cnn {\n    channels: 0\n  }\n}\n", 7,
                    {"model.mappo_cnn.channels: must be in 1..1024, got 0"});
  expect_bad_config(base + "model {\n  mappo_cnn { window_radius: 2 conv_layers: 3 }\n}\n", 6,
                    {"model.mappo_cnn.conv_layers", "window_radius (2)", "got 3"});
  expect_bad_config(base + "model {\n  mappo_cnn { window_radius: 40 }\n}\n", 6,
                    {"model.mappo_cnn.window_radius: must be in 1..32, got 40"});
}

TEST_F(RunConfigTest, ModelNodeChannelsMustMatchTheFeatures) {
  const std::string base = warehouse_config("robots: 3");
  expect_bad_config(base + "model {\n  mappo_cnn { node_channels: 13 }\n}\n", 6,
                    {"model.mappo_cnn.node_channels: must be 9", "got 13"});
  const RunSetup ok = parse_run_config(
      base + "model { mappo_cnn { node_channels: 13 } features { direction_channels: true } }\n",
      "inline.textproto");
  EXPECT_EQ(ok.model.mappo_cnn.node_channels, 13);
}

TEST_F(RunConfigTest, UnknownModelFieldOrTwoKinds) {
  expect_bad_config(warehouse_config("robots: 3") + "model {\n  mappo_cnn { layers: 2 }\n}\n", 6,
                    {"layers"});
  // The oneof takes one kind; protobuf text format rejects the second.
  expect_bad_config(
      warehouse_config("robots: 3") + "model {\n  graphprox { }\n  mappo_cnn { }\n}\n", 7,
      {"mappo_cnn"});
}

TEST_F(RunConfigTest, ZeroMaxSteps) {
  expect_bad_config(warehouse_config("robots: 3") +
                        "sim {\n"
                        "  lifelong_goals: false\n"
                        "  max_steps: 0\n"
                        "}\n",
                    7, {"sim.max_steps", "got 0"});
}

TEST_F(RunConfigTest, RewardWeightsMustBeFinite) {
  const std::string base = warehouse_config("robots: 3");  // 4 lines
  expect_bad_config(base + "sim { reward { wall: -inf } }\n", 5, {"sim.reward.wall", "got -inf"});
  expect_bad_config(base + "sim {\n  reward { goal: nan }\n}\n", 6, {"sim.reward.goal", "got nan"});
}

TEST_F(RunConfigTest, TransportSettings) {
  const RunSetup d = parse_run_config(warehouse_config("robots: 3"), "inline.textproto");
  EXPECT_EQ(d.transport.domain_id, transport::TransportSettings{}.domain_id);
  EXPECT_EQ(d.transport.max_blocking_time_s, transport::TransportSettings{}.max_blocking_time_s);
  const RunSetup s = parse_run_config(
      warehouse_config("robots: 3") +
          "transport { domain_id: 42 max_blocking_time_s: 2.5 heartbeat_period_s: 0.5\n"
          "  trajectory_queue: 16 heartbeat_queue: 8 max_chunk_bytes: 100000\n"
          "  max_weights_bytes: 2000000 max_message_bytes: 4096 }\n",
      "inline.textproto");
  EXPECT_EQ(s.transport.domain_id, 42u);
  EXPECT_EQ(s.transport.max_blocking_time_s, 2.5);
  EXPECT_EQ(s.transport.heartbeat_period_s, 0.5);
  EXPECT_EQ(s.transport.trajectory_queue, 16u);
  EXPECT_EQ(s.transport.heartbeat_queue, 8u);
  EXPECT_EQ(s.transport.max_chunk_bytes, 100000u);
  EXPECT_EQ(s.transport.max_weights_bytes, 2000000u);
  EXPECT_EQ(s.transport.max_message_bytes, 4096u);
}

TEST_F(RunConfigTest, BadTransportSettings) {
  const std::string base = warehouse_config("robots: 3");  // 4 lines
  expect_bad_config(base + "transport {\n  domain_id: 231\n}\n", 6,
                    {"transport.domain_id", "0..230", "got 231"});
  expect_bad_config(base + "transport { max_blocking_time_s: 0 }\n", 5,
                    {"transport.max_blocking_time_s", "got 0"});
  expect_bad_config(base + "transport { heartbeat_period_s: -1 }\n", 5,
                    {"transport.heartbeat_period_s"});
  expect_bad_config(base + "transport { trajectory_queue: 0 }\n", 5,
                    {"transport.trajectory_queue", "got 0"});
  expect_bad_config(base + "transport { max_weights_bytes: 2000000000 }\n", 5,
                    {"transport.max_weights_bytes", "bytes"});
  expect_bad_config(base + "transport { domain: 3 }\n", 5, {"domain"});
}

// A make_security.sh layout with empty files: loading checks only that they exist.
class SecurityConfigTest : public RunConfigTest {
 protected:
  void SetUp() override {
    RunConfigTest::SetUp();
    unsetenv("GRAPHPROX_SECURITY_IDENTITY");
    for (const char* f : {"sec/ca.pem", "sec/governance.p7s", "sec/permissions.p7s",
                          "sec/identities/host-a/cert.pem", "sec/identities/host-a/key.pem",
                          "sec/identities/host-b/cert.pem", "sec/identities/host-b/key.pem",
                          "other/permissions.p7s"}) {
      write(f, "");
    }
  }
  void TearDown() override {
    unsetenv("GRAPHPROX_SECURITY_IDENTITY");
    RunConfigTest::TearDown();
  }
  std::string config(const std::string& security) {
    return write("run.textproto", warehouse_config("robots: 3") + "transport {\n  security {\n" +
                                      security + "  }\n}\n");
  }
};

TEST_F(SecurityConfigTest, OffByDefaultAndWhenDisabled) {
  EXPECT_FALSE(
      parse_run_config(warehouse_config("robots: 3"), "x.textproto").transport.security.enabled);
  // Disabled: nothing is checked, not even a folder that does not exist.
  EXPECT_FALSE(
      load_run_config(config("enabled: false dir: \"nowhere\"\n")).transport.security.enabled);
}

TEST_F(SecurityConfigTest, FilesFromTheFolderAndIdentity) {
  const auto s = load_run_config(config("enabled: true dir: \"sec\" identity: \"host-a\"\n"))
                     .transport.security;
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.identity, "host-a");
  EXPECT_EQ(s.identity_ca, path("sec/ca.pem"));  // relative to the config's folder
  EXPECT_EQ(s.permissions_ca, path("sec/ca.pem"));
  EXPECT_EQ(s.identity_certificate, path("sec/identities/host-a/cert.pem"));
  EXPECT_EQ(s.private_key, path("sec/identities/host-a/key.pem"));
  EXPECT_EQ(s.governance, path("sec/governance.p7s"));
  EXPECT_EQ(s.permissions, path("sec/permissions.p7s"));

  // An explicit file wins over the folder's.
  const auto e = load_run_config(config("enabled: true dir: \"sec\" identity: \"host-a\"\n"
                                        "permissions: \"other/permissions.p7s\"\n"))
                     .transport.security;
  EXPECT_EQ(e.permissions, path("other/permissions.p7s"));
}

TEST_F(SecurityConfigTest, EnvironmentPicksTheIdentity) {
  setenv("GRAPHPROX_SECURITY_IDENTITY", "host-b", 1);
  const auto s = load_run_config(config("enabled: true dir: \"sec\" identity: \"host-a\"\n"
                                        "identity_certificate: \"sec/ca.pem\"\n"))
                     .transport.security;
  EXPECT_EQ(s.identity, "host-b");
  EXPECT_EQ(s.identity_certificate, path("sec/identities/host-b/cert.pem"));
  EXPECT_EQ(s.private_key, path("sec/identities/host-b/key.pem"));

  setenv("GRAPHPROX_SECURITY_IDENTITY", "host-c", 1);
  expect_error_at(
      test::expect_input_error([&] { load_run_config(config("enabled: true dir: \"sec\"\n")); }),
      path("run.textproto"), 6,
      {"transport.security.identity_certificate", "no such file",
       path("sec/identities/host-c/cert.pem"), "GRAPHPROX_SECURITY_IDENTITY"});
}

TEST_F(SecurityConfigTest, MissingFilesNameFileLineAndField) {
  const std::string file = path("run.textproto");
  const auto expect_bad = [&](const std::string& security, int line,
                              const std::vector<std::string>& parts) {
    const std::string cfg = config(security);
    expect_error_at(test::expect_input_error([&] { load_run_config(cfg); }), file, line, parts);
  };
  // The security block opens on line 6; its first field is on line 7.
  expect_bad("enabled: true\n  dir: \"missing\"\n", 8,
             {"transport.security.dir", "no such folder", path("missing")});
  expect_bad("enabled: true dir: \"sec\" identity: \"host-z\"\n", 6,
             {"transport.security.identity_certificate", "no such file",
              path("sec/identities/host-z/cert.pem"), "make_security.sh"});
  expect_bad("enabled: true dir: \"sec\"\n", 6,
             {"transport.security.identity", "required", "GRAPHPROX_SECURITY_IDENTITY"});
  expect_bad("enabled: true dir: \"sec\" identity: \"../x\"\n", 7,
             {"transport.security.identity", "got '../x'"});
  expect_bad("enabled: true dir: \"sec\" identity: \"host-a\"\n  governance: \"gov.p7s\"\n", 8,
             {"transport.security.governance", "no such file", path("gov.p7s")});
  expect_bad("enabled: true\n", 6, {"transport.security.identity_ca", "required"});
}

TEST_F(RunConfigTest, PpoAndActorSettings) {
  const RunSetup d = parse_run_config(warehouse_config("robots: 5"), "inline.textproto");
  EXPECT_EQ(d.ppo.clip, PpoConfig{}.clip);
  EXPECT_EQ(d.ppo.lr_schedule, LrSchedule::kConstant);
  EXPECT_TRUE(d.ppo.value_norm);
  EXPECT_EQ(d.actor.envs, ActorConfig{}.envs);
  EXPECT_EQ(d.actor.chunk_steps, ActorConfig{}.chunk_steps);

  const RunSetup s = parse_run_config(
      warehouse_config("robots: 5") +
          "ppo { learning_rate: 0.001 lr_schedule: \"linear\" env_step_budget: 100000\n"
          "      gamma: 0.95 gae_lambda: 0.9 clip: 0.1 value_clip: 0 value_coef: 0.5\n"
          "      entropy_coef: 0.02 epochs: 3 minibatches: 8 max_grad_norm: 0.5\n"
          "      value_norm: false adam_eps: 1e-8 batch_chunks: 4 max_policy_lag: 0 }\n"
          "actor { envs: 16 chunk_steps: 32 }\n",
      "inline.textproto");
  EXPECT_DOUBLE_EQ(s.ppo.learning_rate, 0.001);
  EXPECT_EQ(s.ppo.lr_schedule, LrSchedule::kLinear);
  EXPECT_EQ(s.ppo.env_step_budget, 100000u);
  EXPECT_DOUBLE_EQ(s.ppo.gamma, 0.95);
  EXPECT_DOUBLE_EQ(s.ppo.gae_lambda, 0.9);
  EXPECT_DOUBLE_EQ(s.ppo.clip, 0.1);
  EXPECT_DOUBLE_EQ(s.ppo.value_clip, 0.0);
  EXPECT_DOUBLE_EQ(s.ppo.value_coef, 0.5);
  EXPECT_DOUBLE_EQ(s.ppo.entropy_coef, 0.02);
  EXPECT_EQ(s.ppo.epochs, 3);
  EXPECT_EQ(s.ppo.minibatches, 8);
  EXPECT_DOUBLE_EQ(s.ppo.max_grad_norm, 0.5);
  EXPECT_FALSE(s.ppo.value_norm);
  EXPECT_DOUBLE_EQ(s.ppo.adam_eps, 1e-8);
  EXPECT_EQ(s.ppo.batch_chunks, 4);
  EXPECT_EQ(s.ppo.max_policy_lag, 0);
  EXPECT_EQ(s.actor.envs, 16);
  EXPECT_EQ(s.actor.chunk_steps, 32);
}

TEST_F(RunConfigTest, BadPpoAndActorSettings) {
  const std::string base = warehouse_config("robots: 3");  // 4 lines
  expect_bad_config(base + "ppo {\n  clip: 2\n}\n", 6, {"ppo.clip: must be in (0, 1), got 2"});
  expect_bad_config(base + "ppo { gamma: 1.5 }\n", 5, {"ppo.gamma", "[0, 1]", "got 1.5"});
  expect_bad_config(base + "ppo { learning_rate: 0 }\n", 5, {"ppo.learning_rate", "got 0"});
  expect_bad_config(base + "ppo { entropy_coef: nan }\n", 5, {"ppo.entropy_coef", "got nan"});
  expect_bad_config(base + "ppo { lr_schedule: \"cosine\" }\n", 5,
                    {"ppo.lr_schedule", "\"cosine\""});
  expect_bad_config(base + "ppo { lr_schedule: \"linear\" }\n", 5,
                    {"ppo.lr_schedule", "env_step_budget"});
  expect_bad_config(base + "ppo { epochs: 0 }\n", 5, {"ppo.epochs", "got 0"});
  expect_bad_config(base + "ppo { minibatches: 0 }\n", 5, {"ppo.minibatches", "got 0"});
  expect_bad_config(base + "ppo { max_grad_norm: -1 }\n", 5, {"ppo.max_grad_norm", "got -1"});
  expect_bad_config(base + "ppo { batch_chunks: 0 }\n", 5, {"ppo.batch_chunks", "got 0"});
  expect_bad_config(base + "actor {\n  chunk_steps: 0\n}\n", 6, {"actor.chunk_steps", "got 0"});
  expect_bad_config(base + "actor { envs: 0 }\n", 5, {"actor.envs", "got 0"});
}

TEST_F(RunConfigTest, ImitationAndTrainingFloors) {
  const RunSetup d = parse_run_config(warehouse_config("robots: 5"), "inline.textproto");
  EXPECT_FALSE(d.imitation.enabled());
  EXPECT_FALSE(d.floors.has_value());

  const RunSetup s = parse_run_config(
      warehouse_config("robots: 5") +
          "imitation { expert: \"pibt\" expert_episodes: 0.25 loss_coef: 2 }\n"
          "floors { families { warehouse: 2 maze: 1 } min_size: 20 max_size: 40\n"
          "         min_density: 0.02 max_density: 0.15 max_robots: 100\n"
          "         curriculum { start: 0.05 step: 0.02 advance_success: 95 window: 20 }\n"
          "         lifelong_fraction: 0.25 }\n",
      "inline.textproto");
  EXPECT_EQ(s.imitation.expert, Expert::kPibt);
  EXPECT_DOUBLE_EQ(s.imitation.expert_episodes, 0.25);
  EXPECT_DOUBLE_EQ(s.imitation.loss_coef, 2.0);
  EXPECT_DOUBLE_EQ(s.imitation.ppo_coef, 0.0);
  const ImitationConfig pp =
      parse_run_config(warehouse_config("robots: 5") + "imitation { expert: \"pp\" }\n",
                       "inline.textproto")
          .imitation;
  EXPECT_EQ(pp.expert, Expert::kPp);
  EXPECT_DOUBLE_EQ(pp.pibt_label_coef(), pp.loss_coef) << "PIBT's labels pull as the plans' do";
  const ImitationConfig pp_split =
      parse_run_config(warehouse_config("robots: 5") +
                           "imitation { expert: \"pp\" loss_coef: 0.5 pibt_loss_coef: 0.1 }\n",
                       "inline.textproto")
          .imitation;
  EXPECT_DOUBLE_EQ(pp_split.loss_coef, 0.5);
  EXPECT_DOUBLE_EQ(pp_split.pibt_label_coef(), 0.1);
  EXPECT_DOUBLE_EQ(pp_split.held_label_factor, 1.0) << "held robots' labels pull as the others'";
  const RunSetup held = parse_run_config(
      warehouse_config("robots: 5") +
          "imitation { expert: \"pp\" held_label_factor: 4 }\n"
          "model { features { priority: true pibt_priority: true hold_unsafe_goals: true } }\n",
      "inline.textproto");
  EXPECT_DOUBLE_EQ(held.imitation.held_label_factor, 4.0);
  ASSERT_TRUE(s.floors.has_value());
  const TrainingFloorsConfig& f = *s.floors;
  EXPECT_EQ(f.family_weights, (std::array<double, 4>{2, 0, 0, 1}));
  EXPECT_EQ(f.min_size, 20);
  EXPECT_EQ(f.max_size, 40);
  EXPECT_DOUBLE_EQ(f.min_density, 0.02);
  EXPECT_DOUBLE_EQ(f.max_density, 0.15);
  EXPECT_EQ(f.max_robots, 100);
  EXPECT_TRUE(f.curriculum);
  EXPECT_DOUBLE_EQ(f.curriculum_start, 0.05);
  EXPECT_DOUBLE_EQ(f.curriculum_step, 0.02);
  EXPECT_DOUBLE_EQ(f.curriculum_success, 95.0);
  EXPECT_EQ(f.curriculum_window, 20);
  EXPECT_DOUBLE_EQ(f.lifelong_fraction, 0.25);

  const RunSetup e = parse_run_config(warehouse_config("robots: 5") + "floors {}\n", "x");
  ASSERT_TRUE(e.floors.has_value());
  EXPECT_EQ(e.floors->family_weights, (std::array<double, 4>{1, 1, 1, 1}));
  EXPECT_FALSE(e.floors->curriculum);
}

TEST_F(RunConfigTest, AFloorOfATrainingFamily) {
  const RunSetup s = parse_run_config(
      "map { floor { family: \"rooms\" width: 32 height: 32 seed: 7 } }\nrobots: 60\n", "x");
  EXPECT_EQ(s.map->fingerprint(), generate_floor(FloorFamily::kRooms, 32, 32, 7).fingerprint());
  EXPECT_EQ(s.map_source.rfind("rooms 32x32", 0), 0u) << s.map_source;
  expect_bad_config("map {\n  floor { family: \"caves\" width: 32 height: 32 }\n}\nrobots: 1\n", 2,
                    {"map.floor.family", "\"rooms\"", "\"caves\""});
  expect_bad_config("map { floor { family: \"maze\" width: 300 height: 32 } }\nrobots: 1\n", 1,
                    {"map.floor.width", "got 300"});
  expect_bad_config("map { floor { family: \"maze\" height: 32 } }\nrobots: 1\n", 1,
                    {"map.floor.width", "required"});
}

TEST_F(RunConfigTest, BadImitationAndFloorSettings) {
  const std::string base = warehouse_config("robots: 3");  // 4 lines
  expect_bad_config(base + "imitation { expert: \"cbs\" }\n", 5,
                    {"imitation.expert", "\"pibt\", \"pp\" or \"none\"", "\"cbs\""});
  expect_bad_config(base + "imitation {\n  expert: \"pibt\"\n  expert_episodes: 1.5\n}\n", 7,
                    {"imitation.expert_episodes", "got 1.5"});
  expect_bad_config(base + "imitation { loss_coef: 1 }\n", 5, {"imitation.expert", "pibt"});
  expect_bad_config(base + "imitation {\n  expert: \"pibt\"\n  pibt_loss_coef: 0.1\n}\n", 7,
                    {"imitation.pibt_loss_coef", "\"pp\"", "loss_coef", "got 0.1"});
  expect_bad_config(base + "imitation { expert: \"pp\" pibt_loss_coef: -1 }\n", 5,
                    {"imitation.pibt_loss_coef", "got -1"});
  expect_bad_config(base + "imitation {\n  expert: \"pp\"\n  held_label_factor: 2\n}\n", 7,
                    {"imitation.held_label_factor", "hold_unsafe_goals", "got 2"});
  expect_bad_config(base + "imitation { expert: \"pibt\" held_label_factor: 0 }\n", 5,
                    {"imitation.held_label_factor", "got 0"});
  expect_bad_config(base + "imitation { held_label_factor: 2 }\n", 5, {"imitation.expert", "pibt"});
  expect_bad_config(base + "imitation { expert: \"pibt\" expert_episodes: 0.5 ppo_coef: 1 }\n", 5,
                    {"imitation.ppo_coef", "expert_episodes", "got 1"});
  expect_bad_config(base + "floors { min_size: 4 }\n", 5, {"floors.min_size", "got 4"});
  expect_bad_config(base + "floors { max_size: 300 }\n", 5, {"floors.max_size", "got 300"});
  expect_bad_config(base + "floors {\n  min_size: 30\n  max_size: 20\n}\n", 7,
                    {"floors.max_size", "floors.min_size (30)", "got 20"});
  expect_bad_config(base + "floors { min_density: 0 }\n", 5, {"floors.min_density", "got 0"});
  expect_bad_config(base + "floors { min_density: 0.3 max_density: 0.1 }\n", 5,
                    {"floors.max_density", "0.1", "0.3"});
  expect_bad_config(base + "floors { families { rooms: 0 } }\n", 5, {"floors.families", "above 0"});
  expect_bad_config(base + "floors { families { maze: -1 } }\n", 5,
                    {"floors.families.maze", "got -1"});
  expect_bad_config(base + "floors { curriculum { start: 0.5 } }\n", 5,
                    {"floors.curriculum.start", "got 0.5"});
  expect_bad_config(base + "floors { curriculum { window: 0 } }\n", 5,
                    {"floors.curriculum.window", "got 0"});
  expect_bad_config(base + "floors { lifelong_fraction: 1.5 }\n", 5,
                    {"floors.lifelong_fraction", "got 1.5"});
  expect_bad_config(base + "sim { lifelong_goals: true }\nfloors { lifelong_fraction: 0.5 }\n", 6,
                    {"floors.lifelong_fraction", "sim.lifelong_goals"});
}

TEST_F(RunConfigTest, BadRunId) {
  expect_bad_config(
      "map { warehouse { width: 40 height: 40 } }\n"
      "run_id: \"has spaces/and slash\"\n"
      "robots: 3\n",
      2, {"run_id", "has spaces/and slash"});
}

TEST_F(RunConfigTest, BadWarehouseSettings) {
  expect_bad_config("map {\n  warehouse {\n    width: 40\n    height: 4\n  }\n}\nrobots: 3\n", 4,
                    {"map.warehouse.height", "got 4"});
  expect_bad_config("map { warehouse { height: 40 } }\nrobots: 3\n", 1,
                    {"map.warehouse.width", "required"});
}

TEST_F(RunConfigTest, MalformedMapFileNamesTheMapAndItsLine) {
  const std::string map =
      write("maps/bad.map", "type octile\nheight 3\nwidth 3\nmap\n...\n.?.\n...\n");
  const std::string path = write("bad.textproto", "map { file: \"maps/bad.map\" }\nrobots: 2\n");
  expect_error_at(test::expect_input_error([&] { load_run_config(path); }), map, 6,
                  {"unknown map character '?'"});
}

TEST_F(RunConfigTest, MalformedScenarioNamesTheScenarioAndItsLine) {
  const std::string scen = write("bad.scen",
                                 "version 1\n"
                                 "0\trandom-32-32-20.map\t32\t32\t0\t0\t1\t0\t1\n"
                                 "0\trandom-32-32-20.map\t32\t32\t0\t0\t2\t0\t1\n");
  const std::string path = write("bad.textproto", "map { file: " + quoted(kRandomMap) +
                                                      " }\n"
                                                      "tasks { scenario { file: \"bad.scen\" } }\n"
                                                      "robots: 2\n");
  expect_error_at(test::expect_input_error([&] { load_run_config(path); }), scen, 3,
                  {"duplicate start (0,0)"});
}

TEST_F(RunConfigTest, ScenarioWithFewerRowsThanRobots) {
  expect_bad_config("map { file: " + quoted(kRandomMap) +
                        " }\n"
                        "tasks { scenario { file: " +
                        quoted(kRandomScen) +
                        " } }\n"
                        "robots: 410\n",
                    3, {"robots: 410 robots", "409 rows"});
}

TEST_F(RunConfigTest, SyntaxErrorHasALine) {
  // The unclosed map block makes "robots" a field of MapSource: the brace is named.
  expect_bad_config("map { warehouse { width: 40 height: 40 }\nrobots: 3\n", 1,
                    {"map: `{` opened at line 1 is never closed", "robots", "MapSource"});
  expect_bad_config("run_id: \"x\"\nmap { warehouse { width: 40 height: 40 } }\nrobots 3\n", 3,
                    {"robots"});
  expect_bad_config("run_id: \"x\"\nmap { warehouse { width: 40 height: 40 } }\n}\nrobots: 3\n", 3,
                    {});
}

TEST_F(RunConfigTest, MissingConfigFile) {
  const std::string path = (dir_ / "absent.textproto").string();
  expect_error_at(test::expect_input_error([&] { load_run_config(path); }), path, 0,
                  {"cannot open"});
}

}  // namespace
}  // namespace gp
