// util/proto_json: messages as JSON with numbers as numbers, every scalar,
// maps as objects, unset sub-messages left out.

#include "util/proto_json.h"

#include <gtest/gtest.h>

#include "json_reader.h"
#include "wire.pb.h"

namespace gp {
namespace {

TEST(ProtoJson, StatusBecomesOneLineWithNumbersAndMaps) {
  graphprox::proto::Status s;
  s.set_run_id("run \"7\"");
  s.set_policy_version(18446744073709551615ull);
  s.set_samples_per_s(1234.5);
  (*s.mutable_dropped())["stale"] = 3;
  (*s.mutable_dropped())["oversize"] = 1;
  s.set_finished(true);
  const std::string line = proto_to_json_line(s);
  EXPECT_EQ(line.find('\n'), std::string::npos);
  const test::Json j = test::parse_json(line);
  EXPECT_EQ(j["run_id"].string, "run \"7\"");
  EXPECT_EQ(j["policy_version"].type, test::Json::Type::kNumber);
  EXPECT_DOUBLE_EQ(j["policy_version"].number, 18446744073709551615.0);
  EXPECT_DOUBLE_EQ(j["samples_per_s"].number, 1234.5);
  EXPECT_DOUBLE_EQ(j["dropped"]["stale"].number, 3);
  EXPECT_DOUBLE_EQ(j["dropped"]["oversize"].number, 1);
  EXPECT_TRUE(j["finished"].boolean);
  // Scalars at their default are written too.
  EXPECT_DOUBLE_EQ(j["updates"].number, 0);
  EXPECT_EQ(j["phase"].string, "starting");  // an enum at its default: its first name
}

TEST(ProtoJson, RepeatedEnumsBytesAndUnsetMessages) {
  graphprox::proto::TrajectoryChunk c;
  c.add_positions(4);
  c.add_positions(-1);
  c.set_actions(std::string("\x01\x02\x03", 3));
  graphprox::proto::EpisodeEnd* end = c.add_episode_ends();
  end->set_step(2);
  const test::Json j = test::parse_json(proto_to_json_line(c));
  ASSERT_EQ(j["positions"].array.size(), 2u);
  EXPECT_DOUBLE_EQ(j["positions"].array[1].number, -1);
  EXPECT_DOUBLE_EQ(j["actions"].number, 3);  // bytes: their length
  ASSERT_EQ(j["episode_ends"].array.size(), 1u);
  EXPECT_FALSE(j["episode_ends"].array[0].has("metrics"));  // unset sub-message

  graphprox::proto::Control ctl;
  ctl.set_command(graphprox::proto::Control::COMMAND_STOP);
  EXPECT_EQ(test::parse_json(proto_to_json_line(ctl))["command"].string, "COMMAND_STOP");
}

}  // namespace
}  // namespace gp
