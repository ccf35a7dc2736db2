// Config errors that teach: an unknown field gets "did you mean", a count
// outside its range gets the range (also when protobuf itself cannot read
// it: negative, or past the field's type), a `{` never closed is pointed at
// where it opened, and protobuf's own messages keep file:line:column.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/count_ranges.h"
#include "config/run_config.h"
#include "config/text_scan.h"
#include "modelspec/model_proto.h"
#include "test_support.h"
#include "util/input_error.h"

namespace gp {
namespace {

const std::string kFile = "cfg.textproto";
const std::string kMap = "map { warehouse { width: 40 height: 40 } }\n";  // line 1

// The error parse_run_config gives for `text`; fails the test if it loads.
InputError error_of(const std::string& text) {
  return test::expect_input_error([&] { parse_run_config(text, kFile); });
}

// Expects "cfg.textproto:<line>[:<column>]: " and every part.
void expect_error(const std::string& text, int line, int column,
                  const std::vector<std::string>& parts) {
  const InputError e = error_of(text);
  const std::string what = e.what();
  std::string prefix = kFile + ":" + std::to_string(line);
  if (column > 0) prefix += ":" + std::to_string(column);
  EXPECT_EQ(what.rfind(prefix + ": ", 0), 0u) << "'" << what << "' should start with " << prefix;
  EXPECT_EQ(e.line(), line) << what;
  if (column > 0) {
    EXPECT_EQ(e.column(), column) << what;
  }
  for (const std::string& p : parts) {
    EXPECT_NE(what.find(p), std::string::npos) << "'" << what << "' should mention '" << p << "'";
  }
}

// ---------------------------------------------------------------- unknown fields

TEST(ConfigErrors, UnknownFieldSuggestsTheNearestFieldOfItsSection) {
  expect_error(kMap + "robots: 3\nsim {\n  max_step: 100\n}\n", 4, 3,
               {"sim.max_step", "did you mean `max_steps`?"});
  expect_error(kMap + "robots: 3\nactor { evns: 4 }\n", 3, 9,
               {"actor.evns", "did you mean `envs`?"});
  expect_error(kMap + "robtos: 3\n", 2, 1, {"robtos", "at the top level", "`robots`"});
  // A name that contains a field ("envs" in "envs_per_actor") points at it.
  expect_error(kMap + "robots: 3\nactor { envs_per_actor: 4 }\n", 3, 9,
               {"actor.envs_per_actor", "did you mean `envs`?"});
  // Only names valid in that section are offered: sim has max_steps, ppo does not.
  const std::string ppo = error_of(kMap + "robots: 3\nppo { max_step: 1 }\n").what();
  EXPECT_EQ(ppo.find("max_steps"), std::string::npos) << ppo;
}

TEST(ConfigErrors, UnknownFieldThatBelongsToAnotherSectionNamesIt) {
  expect_error(kMap + "robots: 3\nepisodes: 4\n", 3, 1,
               {"episodes", "did you mean `eval.episodes`", "eval { episodes: ... }"});
  expect_error(kMap + "robots: 3\nsim { chunk_steps: 4 }\n", 3, 7,
               {"sim.chunk_steps", "`actor.chunk_steps`"});
}

TEST(ConfigErrors, UnknownFieldWithNothingNearListsTheFieldsOfItsSection) {
  expect_error("map {\n  warehouse { width: 40 height: 40 }\n  colour: \"red\"\n}\nrobots: 3\n", 3,
               3, {"map.colour", "MapSource", "the fields here are file, warehouse"});
  expect_error(kMap + "robots: 3\ntasks { random { count: 1 } }\n", 3, 18,
               {"tasks.random.count", "RandomTasks", "it takes no fields"});
}

// ---------------------------------------------------------------- counts

TEST(ConfigErrors, NegativeCountSaysTheAllowedRange) {
  expect_error(kMap + "robots: 3\nactor {\n  envs: -3\n}\n", 4, 9,
               {"actor.envs: must be in 1..4096, got -3"});
  expect_error(kMap + "robots: -3\n", 2, 9, {"robots: must be at least 1, got -3"});
  expect_error(kMap + "robots: 3\nmodel { graphprox { layers: -1 } }\n", 3, 29,
               {"model.graphprox.layers: must be in 0..64, got -1"});
  expect_error("map { warehouse { width: -40 height: 40 } }\nrobots: 3\n", 1, 26,
               {"map.warehouse.width: must be in 8..4096, got -40"});
  // A seed has no range of its own: the type's.
  expect_error(kMap + "robots: 3\nseed: -1\n", 3, 7,
               {"seed: must be a whole number in 0..18446744073709551615, got -1"});
}

TEST(ConfigErrors, CountPastItsTypeSaysTheAllowedRange) {
  expect_error(kMap + "robots: 3\nactor { envs: 99999999999 }\n", 3, 15,
               {"actor.envs: must be in 1..4096, got 99999999999"});
}

TEST(ConfigErrors, CountOutOfRangeSaysTheAllowedRange) {
  expect_error(kMap + "robots: 3\nactor { envs: 5000 }\n", 3, 0,
               {"actor.envs: must be in 1..4096, got 5000"});
  expect_error(kMap + "robots: 3\nppo { epochs: 0 }\n", 3, 0,
               {"ppo.epochs: must be in 1..1000, got 0"});
  expect_error(kMap + "robots: 3\nmodel { graphprox { width: 0 } }\n", 3, 0,
               {"model.graphprox.width: must be in 1..4096, got 0"});
  expect_error(kMap + "robots: 3\ntransport { max_chunk_bytes: 10 }\n", 3, 0,
               {"transport.max_chunk_bytes: must be in 64..1073741824 bytes, got 10"});
}

TEST(ConfigErrors, NotAWholeNumberKeepsProtobufsWordsAndAddsTheRange) {
  expect_error(kMap + "robots: 2.5\n", 2, 9, {"robots: Expected integer", "at least 1"});
  expect_error(kMap + "robots: 3\nsim { max_steps: \"many\" }\n", 3, 18,
               {"sim.max_steps: Expected integer", "\"many\"", "must be in 1..1000000"});
}

// The ranges the loader applies to the model section are the ones the model
// reader enforces (modelspec/model_proto.cc): each bound passes, one past fails.
TEST(ConfigErrors, ModelRangesAgreeWithTheModelReader) {
  namespace pb = ::graphprox::proto;
  const auto accepts = [](const std::string& path, uint64_t v) {
    pb::ModelConfig m;
    const std::string kind = path.substr(6, path.find('.', 6) - 6);  // after "model."
    const std::string field = path.substr(path.rfind('.') + 1);
    google::protobuf::Message* section =
        kind == "graphprox"   ? static_cast<google::protobuf::Message*>(m.mutable_graphprox())
        : kind == "mappo_cnn" ? static_cast<google::protobuf::Message*>(m.mutable_mappo_cnn())
                              : static_cast<google::protobuf::Message*>(m.mutable_features());
    if (kind == "mappo_cnn") {  // room for conv_layers <= window_radius
      m.mutable_mappo_cnn()->set_window_radius(32);
      m.mutable_mappo_cnn()->set_conv_layers(1);
    }
    if (field == "hold_patience" || field == "hold_protected_stall") {  // with what they need
      m.mutable_features()->set_priority(true);
      m.mutable_features()->set_pibt_priority(true);
      m.mutable_features()->set_hold_unsafe_goals(true);
    }
    const auto* f = section->GetDescriptor()->FindFieldByName(field);
    EXPECT_NE(f, nullptr) << path;
    if (!f) return false;
    section->GetReflection()->SetUInt32(section, f, static_cast<uint32_t>(v));
    try {
      model_spec_from_proto(m, MissingFields::kUseDefaults);
      return true;
    } catch (const ModelSpecError&) {
      return false;
    }
  };
  int checked = 0;
  for (const char* path :
       {"model.graphprox.layers", "model.graphprox.width", "model.graphprox.actor_radius",
        "model.graphprox.hidden", "model.mappo_cnn.window_radius", "model.mappo_cnn.channels",
        "model.mappo_cnn.conv_layers", "model.mappo_cnn.critic_conv_layers",
        "model.mappo_cnn.hidden", "model.features.max_distance", "model.features.hold_patience",
        "model.features.hold_protected_stall"}) {
    SCOPED_TRACE(path);
    const auto range = count_range(path);
    ASSERT_TRUE(range.has_value());
    EXPECT_TRUE(accepts(path, range->lo));
    EXPECT_TRUE(accepts(path, range->hi));
    if (range->lo > 0) {
      EXPECT_FALSE(accepts(path, range->lo - 1));
    }
    EXPECT_FALSE(accepts(path, range->hi + 1));
    ++checked;
  }
  EXPECT_EQ(checked, 12);
}

// ---------------------------------------------------------------- braces

TEST(ConfigErrors, UnclosedBracePointsAtWhereItOpened) {
  // The unclosed sim block swallows the lines after it: the brace is the error.
  expect_error(kMap + "sim {\n  max_steps: 100\n\nrobots: 3\n", 2, 5,
               {"sim: `{` opened at line 2 is never closed", "robots"});
  // At the end of the file.
  expect_error(kMap + "robots: 3\nppo {\n  epochs: 3\n", 3, 5,
               {"ppo: `{` opened at line 3 is never closed (the file ends inside it)"});
  // Nested: the inner one is reported.
  expect_error("robots: 3\nmap {\n  warehouse {\n    width: 40 height: 40\n}\n", 2, 5,
               {"map: `{` opened at line 2 is never closed"});
  // Braces inside comments and strings do not count.
  expect_error(kMap + "# a { in a comment\nrun_id: \"a{b\"\nrobots: 3\nsim {\n", 5, 5,
               {"sim: `{` opened at line 5"});
}

TEST(ConfigErrors, ClosingBraceThatClosesNothingIsNamed) {
  expect_error(kMap + "}\nrobots: 3\n", 2, 1, {"`}` closes no block"});
}

TEST(ConfigErrors, ProtobufMessagesKeepFileLineAndColumn) {
  // (protobuf reports this one after the value)
  expect_error(kMap + "robots: 3\nsim { lifelong_goals: maybe }\n", 3, 29,
               {"sim.lifelong_goals", "maybe"});
  expect_error(kMap + "robots: 3\nsim { goal_rule: \"textbook\" }\n", 3, 0,
               {"sim.goal_rule", "\"stay\" or \"standard\"", "\"textbook\""});
  expect_error(kMap + "robots: 3\nsim { lifelong_goals: true goal_rule: \"standard\" }\n", 3, 0,
               {"sim.goal_rule", "lifelong"});
  expect_error(kMap + "robots 3\n", 2, 8, {"robots", "Expected \":\""});
  expect_error(kMap + "run_id: \"x\n", 2, 11, {"run_id", "String literals cannot cross line"});
}

// ---------------------------------------------------------------- the scanner itself

TEST(TextScan, BlocksFieldAndTokenAtAPosition) {
  const std::string text = "a { b: 1\n  c { d: -3 } e: 2 }\n";
  TextPlace p = scan_text(text, 1, 9);  // at "-3"
  ASSERT_EQ(p.blocks.size(), 2u);
  EXPECT_EQ(p.blocks[0].field, "a");
  EXPECT_EQ(p.blocks[0].line, 1);
  EXPECT_EQ(p.blocks[0].column, 3);
  EXPECT_EQ(p.blocks[1].field, "c");
  EXPECT_EQ(p.blocks[1].line, 2);
  EXPECT_EQ(p.blocks[1].column, 5);
  EXPECT_EQ(p.field, "d");
  EXPECT_EQ(p.field_line, 2);
  EXPECT_EQ(p.field_column, 7);
  EXPECT_EQ(p.token, "-3");
  p = scan_text(text, 1, 14);  // at "e"
  ASSERT_EQ(p.blocks.size(), 1u);
  EXPECT_EQ(p.field, "c");  // the block just closed
  EXPECT_EQ(p.token, "e");
  EXPECT_TRUE(scan_to_end(text).blocks.empty());
  EXPECT_EQ(scan_to_end("x { y < z: 1 >").blocks.size(), 1u);
}

}  // namespace
}  // namespace gp
