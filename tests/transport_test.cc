// The DDS transport end to end: real Cyclone DDS on loopback, real processes
// (tests/transport_peer.cc as the other side). Each test runs in its own
// process (gtest_discover_tests), so the pid gives it its own domain id and
// run id (= partition). Every wait is bounded by a timeout; nothing asserts
// how long anything took.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_ids.h"
#include "transport/dds_domain.h"
#include "transport/dds_error.h"
#include "transport/dds_node.h"
#include "util/child_process.h"
#include "util/input_error.h"

namespace gp::transport {
namespace {

using std::chrono::milliseconds;

constexpr double kTimeout = 30.0;  // bounds every wait; a healthy run takes well under a second
constexpr milliseconds kWait(30000);

// A peer process whose stdout the test reads.
ChildProcess start(const std::vector<std::string>& argv) {
  return ChildProcess(argv, {{}, "", true});
}

// Its exit status; -1 when it died of a signal or is still running after kWait.
int exit_status(ChildProcess& child) {
  const auto e = child.wait_for(kWait);
  return e && e->exited ? e->status : -1;
}

class TransportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_FALSE(user_config_given()) << "unset CYCLONEDDS_URI: tests run on the loopback config";
    settings.domain_id = test::test_domain();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    run_id = "t" + std::to_string(getpid()) + "-" + info->name();
  }

  std::vector<std::string> peer(const std::string& mode,
                                std::vector<std::string> extra = {}) const {
    std::vector<std::string> argv = {TRANSPORT_PEER, mode,
                                     "--run-id",     run_id,
                                     "--domain",     std::to_string(settings.domain_id),
                                     "--timeout",    std::to_string(kTimeout)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }

  static proto::TrajectoryChunk chunk(uint32_t env_id) {
    proto::TrajectoryChunk c;
    c.set_env_id(env_id);
    c.set_actions(std::string(1000, 'a'));
    return c;
  }

  // The number in "key=<n>" of a "counters ..." line; -1 if absent.
  static long long field(const std::string& line, const std::string& key) {
    const size_t at = line.find(" " + key + "=");
    if (at == std::string::npos) return -1;
    return std::stoll(line.substr(at + key.size() + 2));
  }

  TransportSettings settings;
  std::string run_id;
};

TEST_F(TransportTest, ChunksArriveInOrderWithoutGaps) {
  settings.trajectory_queue = 8;  // small queues: the writer is throttled by the reader
  DdsNode node(run_id, "learner", settings);
  TrajectoryReader reader = node.reader<proto::TrajectoryChunk>();
  ChildProcess child =
      start(peer("send-chunks", {"--count", "300", "--bytes", "2000", "--queue", "8"}));
  ASSERT_TRUE(child.wait_for_line("ready", kWait));
  for (uint32_t i = 0; i < 300; ++i) {
    auto c = reader.take(kTimeout);
    ASSERT_TRUE(c) << "chunk " << i << " did not arrive";
    ASSERT_EQ(c->message.env_id(), i);
    EXPECT_EQ(c->message.actions().size(), 2000u);
    EXPECT_EQ(c->info.sequence, i + 1);
  }
  EXPECT_TRUE(child.wait_for_line("sent 300", kWait));
  EXPECT_EQ(exit_status(child), 0);
  const auto counts = node.counters();
  EXPECT_EQ(counts.at("accepted"), 300u);
  EXPECT_EQ(counts.at("gap"), 0u);
  EXPECT_EQ(counts.at("duplicate"), 0u);
}

// A reader that leaves cleanly is unmatched at once; with a four-sample
// queue and a 3 s blocking time, later writes would time out if the writer
// still waited for its acknowledgements (as it does for a reader that
// vanished without deleting itself, until the 10 s lease expires).
TEST_F(TransportTest, PeerThatExitsCleanlyDoesNotStallTheWriter) {
  settings.trajectory_queue = 4;
  settings.max_blocking_time_s = 3.0;
  DdsNode node(run_id, "actor-1", settings);
  TrajectoryWriter writer = node.writer<proto::TrajectoryChunk>();
  ChildProcess child = start(peer("receive-chunks", {"--count", "100"}));
  ASSERT_TRUE(writer.wait_for_readers(1, kTimeout));
  for (uint32_t i = 0; i < 100; ++i) writer.write(chunk(i));
  auto done = child.wait_for_line("received", kWait);
  ASSERT_TRUE(done);
  EXPECT_EQ(*done, "received 100 in_order=1");
  auto counts = child.wait_for_line("counters", kWait);
  ASSERT_TRUE(counts);
  EXPECT_EQ(field(*counts, "gap"), 0);
  EXPECT_EQ(field(*counts, "accepted"), 100);
  EXPECT_EQ(exit_status(child), 0);
  for (int i = 0; i < 3000 && writer.matched_readers() > 0; ++i) usleep(10000);
  EXPECT_EQ(writer.matched_readers(), 0u);
  for (uint32_t i = 100; i < 300; ++i) ASSERT_NO_THROW(writer.write(chunk(i))) << "chunk " << i;
}

TEST_F(TransportTest, SigtermedPeerDeletesItsReaderAndDoesNotStallTheWriter) {
  settings.trajectory_queue = 4;
  settings.max_blocking_time_s = 3.0;
  DdsNode node(run_id, "actor-1", settings);
  TrajectoryWriter writer = node.writer<proto::TrajectoryChunk>();
  ChildProcess child = start(peer("receive-chunks", {"--count", "1000000"}));
  ASSERT_TRUE(writer.wait_for_readers(1, kTimeout));
  for (uint32_t i = 0; i < 20; ++i) writer.write(chunk(i));
  ASSERT_TRUE(child.wait_for_line("progress 20", kWait));
  child.signal(SIGTERM);
  EXPECT_TRUE(child.wait_for_line("stopped", kWait));
  EXPECT_EQ(exit_status(child), 0);
  for (int i = 0; i < 3000 && writer.matched_readers() > 0; ++i) usleep(10000);
  EXPECT_EQ(writer.matched_readers(), 0u);
  for (uint32_t i = 20; i < 220; ++i) ASSERT_NO_THROW(writer.write(chunk(i))) << "chunk " << i;
}

TEST_F(TransportTest, LateReaderGetsTheNewestWeightsStatusAndStopAtOnce) {
  ChildProcess child = start(peer("send-latest", {"--bytes", "100000"}));
  ASSERT_TRUE(child.wait_for_line("ready", kWait));
  DdsNode node(run_id, "actor-2", settings);  // joins after everything was written
  WeightsReader weights = node.reader<proto::PolicyWeights>();
  StatusReader status = node.reader<proto::Status>();
  ControlReader control = node.reader<proto::Control>();
  auto w = weights.take(kTimeout);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->message.version(), 3u);  // keep-last 1: the newest only
  ASSERT_EQ(w->message.tensors_size(), 1);
  EXPECT_EQ(w->message.tensors(0).data().size(), 100000u);
  EXPECT_EQ(w->info.sequence, 3u);
  auto s = status.take(kTimeout);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->message.policy_version(), 3u);
  EXPECT_EQ(s->message.run_id(), run_id);
  auto c = control.take(kTimeout);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->message.command(), proto::Control::COMMAND_STOP);
  EXPECT_FALSE(weights.take(0.2));  // versions 1 and 2 are not replayed
  child.signal(SIGTERM);
  EXPECT_EQ(exit_status(child), 0);
}

TEST_F(TransportTest, BadEnvelopesAreRejectedAndCountedByReason) {
  settings.max_chunk_bytes = 1024;
  DdsNode node(run_id, "learner", settings);
  TrajectoryReader reader = node.reader<proto::TrajectoryChunk>();
  ChildProcess child = start(peer("send-bad", {"--bytes", "4096"}));
  std::vector<uint64_t> sequences;
  for (int i = 0; i < 4; ++i) {
    auto c = reader.take(kTimeout);
    ASSERT_TRUE(c) << "accepted sample " << i << " did not arrive";
    sequences.push_back(c->info.sequence);
    EXPECT_EQ(c->message.env_id(), c->info.sequence);
  }
  EXPECT_EQ(sequences, (std::vector<uint64_t>{1, 2, 7, 8}));
  const std::map<std::string, uint64_t> expected = {
      {"accepted", 4},  {"oversize", 1},  {"run_id", 1},    {"unknown_kind", 1}, {"wrong_kind", 1},
      {"malformed", 1}, {"duplicate", 1}, {"reordered", 1}, {"gap", 3}};
  EXPECT_EQ(reader.counters(), expected);
  EXPECT_EQ(node.counters(), expected);
  EXPECT_TRUE(child.wait_for_line("sent", kWait));
  child.signal(SIGTERM);
  EXPECT_EQ(exit_status(child), 0);
}

TEST_F(TransportTest, HeartbeatsArrive) {
  DdsNode node(run_id, "monitor", settings);
  HeartbeatReader reader = node.reader<proto::Heartbeat>();
  ChildProcess child = start(peer("heartbeat", {"--period", "0.02"}));
  auto h = reader.take(kTimeout);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->message.pid(), static_cast<uint32_t>(child.pid()));
  EXPECT_EQ(h->message.state(), graphprox::proto::running);
  EXPECT_EQ(h->info.sender_id, "peer-" + std::to_string(child.pid()));
  auto next = reader.take(kTimeout);  // best-effort, but periodic: another one comes
  ASSERT_TRUE(next);
  EXPECT_GT(next->message.env_steps(), h->message.env_steps());
  child.signal(SIGTERM);
  EXPECT_TRUE(child.wait_for_line("stopped", kWait));
  EXPECT_EQ(exit_status(child), 0);
}

// Two nodes of different runs in one process share the domain; the run's
// partition keeps them apart entirely (nothing is even received).
TEST_F(TransportTest, AnotherRunIsInvisible) {
  DdsNode mine(run_id, "learner", settings);
  DdsNode other(run_id + "-other", "actor-1", settings);
  TrajectoryReader reader = mine.reader<proto::TrajectoryChunk>();
  TrajectoryWriter writer = other.writer<proto::TrajectoryChunk>();
  EXPECT_FALSE(writer.wait_for_readers(1, 0.5));
  writer.write(chunk(0));
  EXPECT_FALSE(reader.take(0.3));
  EXPECT_EQ(mine.counters().at("accepted"), 0u);
  EXPECT_EQ(mine.counters().at("run_id"), 0u);
}

// Two runs with the same run id in different partitions (what `graphprox
// train` gives each local run) are as far apart as two runs.
TEST_F(TransportTest, SameRunIdInAnotherPartitionIsInvisible) {
  TransportSettings elsewhere = settings;
  elsewhere.partition = default_partition(run_id) + ".other-host-1";
  DdsNode mine(run_id, "learner", settings);
  DdsNode other(run_id, "actor-1", elsewhere);
  EXPECT_EQ(mine.partition(), "graphprox." + run_id);
  EXPECT_EQ(other.partition(), "graphprox." + run_id + ".other-host-1");
  TrajectoryReader reader = mine.reader<proto::TrajectoryChunk>();
  TrajectoryWriter writer = other.writer<proto::TrajectoryChunk>();
  EXPECT_FALSE(writer.wait_for_readers(1, 0.5));
  writer.write(chunk(0));
  EXPECT_FALSE(reader.take(0.3));
  EXPECT_EQ(mine.counters().at("accepted"), 0u);
}

TEST_F(TransportTest, ShutdownIsIdempotentAndLaterUseFailsCleanly) {
  DdsNode node(run_id, "learner", settings);
  TrajectoryWriter writer = node.writer<proto::TrajectoryChunk>();
  TrajectoryReader reader = node.reader<proto::TrajectoryChunk>();
  node.shutdown();
  node.shutdown();
  EXPECT_TRUE(node.is_shut_down());
  EXPECT_FALSE(reader.take(0.1));
  try {
    writer.write(chunk(0));
    ADD_FAILURE() << "write after shutdown did not throw";
  } catch (const TransportError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_ALREADY_DELETED);
  }
  EXPECT_THROW(node.writer<proto::Status>(), TransportError);
  // A new node on the same domain works after the old one is gone.
  DdsNode again(run_id, "learner", settings);
  StatusWriter status = again.writer<proto::Status>();
  EXPECT_NO_THROW(status.write(proto::Status()));
}

TEST_F(TransportTest, WriterRefusesPayloadsAboveTheLimit) {
  settings.max_chunk_bytes = 500;
  DdsNode node(run_id, "actor-1", settings);
  TrajectoryWriter writer = node.writer<proto::TrajectoryChunk>();
  try {
    writer.write(chunk(0));  // 1000 bytes of actions
    ADD_FAILURE() << "oversize write did not throw";
  } catch (const TransportError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_NE(std::string(e.what()).find("above the limit"), std::string::npos) << e.what();
  }
}

TEST_F(TransportTest, ErrorsCarryTheDdsText) {
  const TransportError e("dds_write (trajectory)", DDS_RETCODE_TIMEOUT);
  EXPECT_EQ(std::string(e.what()), std::string("dds_write (trajectory): ") +
                                       dds_strretcode(DDS_RETCODE_TIMEOUT) + " (-10)");
}

TEST(TransportConfig, LoopbackConfigPinsLoAndTurnsMulticastOff) {
  const std::string& xml = loopback_config_xml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>"), std::string::npos);
}

std::string read_source_file(const std::string& relative) {
  std::ifstream in(std::string(GRAPHPROX_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The XML without comments and without whitespace between tags.
std::string compact_xml(const std::string& xml) {
  static const std::regex kComment("<!--[\\s\\S]*?-->");
  static const std::regex kBetweenTags(">\\s+<");
  std::string s = std::regex_replace(xml, kComment, "");
  s = std::regex_replace(s, kBetweenTags, "><");
  const size_t first = s.find_first_not_of(" \n");
  const size_t last = s.find_last_not_of(" \n");
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

TEST(TransportConfig, DeployedLoopbackFileIsTheBuiltInConfig) {
  EXPECT_EQ(compact_xml(read_source_file("deploy/cyclonedds/loopback.xml")), loopback_config_xml());
}

// Filled with lo and 127.0.0.1 so that checking it sends nothing off the host.
TEST(TransportConfig, MultiHostTemplateIsAConfigCycloneAccepts) {
  std::string xml = read_source_file("deploy/cyclonedds/multihost.xml.in");
  ASSERT_FALSE(xml.empty());
  xml = std::regex_replace(xml, std::regex("@INTERFACE@"), "lo");
  xml = std::regex_replace(xml, std::regex("@MULTICAST@"), "false");
  xml = std::regex_replace(xml, std::regex("@PEERS@"), "<Peer address=\"127.0.0.1\"/>");
  const dds_domainid_t domain = test::test_domain();
  const dds_entity_t d = dds_create_domain(domain, compact_xml(xml).c_str());
  ASSERT_GT(d, 0) << dds_strretcode(d);
  const dds_entity_t p = dds_create_participant(domain, nullptr, nullptr);
  EXPECT_GT(p, 0) << dds_strretcode(p);
  EXPECT_EQ(dds_delete(d), DDS_RETCODE_OK);
}

TEST(TransportConfig, DomainOverrideFromTheEnvironment) {
  TransportSettings s;
  setenv("GRAPHPROX_DDS_DOMAIN", "17", 1);
  apply_environment_overrides(s);
  EXPECT_EQ(s.domain_id, 17u);
  setenv("GRAPHPROX_DDS_DOMAIN", "231", 1);
  EXPECT_THROW(apply_environment_overrides(s), gp::InputError);
  setenv("GRAPHPROX_DDS_DOMAIN", "x", 1);
  EXPECT_THROW(apply_environment_overrides(s), gp::InputError);
  unsetenv("GRAPHPROX_DDS_DOMAIN");
  apply_environment_overrides(s);
  EXPECT_EQ(s.domain_id, 17u);
}

TEST(TransportConfig, PartitionOverrideFromTheEnvironment) {
  TransportSettings s;
  EXPECT_EQ(partition_of("r1", s), "graphprox.r1");
  setenv("GRAPHPROX_DDS_PARTITION", "graphprox.r1.host-42", 1);
  apply_environment_overrides(s);
  EXPECT_EQ(partition_of("r1", s), "graphprox.r1.host-42");
  setenv("GRAPHPROX_DDS_PARTITION", "graphprox.*", 1);
  EXPECT_THROW(apply_environment_overrides(s), gp::InputError);
  unsetenv("GRAPHPROX_DDS_PARTITION");
}

}  // namespace
}  // namespace gp::transport
