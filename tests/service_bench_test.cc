// The service benchmarks as tests, bounded in count and time: 16 synthetic
// actors flood a real learner for a few seconds, and every chunk sent is
// accounted for (received or refused by the transport; trained or dropped
// with a reason), the learner's peak memory stays bounded and it exits 0; a
// short soak run samples every process's memory and ends cleanly.

#include <gtest/gtest.h>
#include <unistd.h>

#include "json_reader.h"
#include "run_command.h"
#include "test_support.h"

namespace gp {
namespace {

const std::string kBin = GRAPHPROX_BIN_DIR;

class ServiceBenchTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    domain_ = std::to_string(20 + getpid() % 200);
    config_ = write("run.textproto", "run_id: \"bench-" + std::to_string(getpid()) +
                                         "\"\n"
                                         "map { warehouse { width: 16 height: 12 } }\n"
                                         "robots: 4\n"
                                         "sim { max_steps: 48 }\n"
                                         "actor { envs: 2 chunk_steps: 16 }\n"
                                         "ppo { batch_chunks: 4 epochs: 1 minibatches: 2 }\n");
  }
  test::RunResult bench(std::vector<std::string> args) {
    std::vector<std::string> argv = {"env", "GRAPHPROX_DDS_DOMAIN=" + domain_, kBin + "/graphprox",
                                     "bench"};
    argv.insert(argv.end(), args.begin(), args.end());
    return test::run_command(argv);
  }
  std::string domain_, config_;
};

TEST_F(ServiceBenchTest, FloodFromSixteenActorsIsAccountedForAndMemoryStaysBounded) {
  const std::string json = path("flood.json");
  const auto r =
      bench({"flood", "--config", config_, "--publishers", "16", "--seconds", "4", "--json", json});
  ASSERT_EQ(r.status, 0) << r.output;
  const test::Json f = read_json_file(json);
  EXPECT_GT(f["sent"].number, 100) << r.output;
  EXPECT_TRUE(f["sent_accounted"].boolean) << r.output;
  EXPECT_TRUE(f["received_accounted"].boolean) << r.output;
  EXPECT_EQ(f["sent"].number, f["received"].number + f["transport_refused"].number);
  EXPECT_GT(f["trained"].number, 0);
  EXPECT_EQ(f["learner_exit_status"].number, 0);
  // The ingest queue and DDS's keep-all limits bound what the learner holds;
  // without them a flood of this size would grow far past this.
  EXPECT_LT(f["learner_peak_rss_bytes"].number, 1.5 * 1024 * 1024 * 1024) << r.output;
}

TEST_F(ServiceBenchTest, SoakSamplesEveryProcessAndEndsCleanly) {
  const std::string json = path("soak.json");
  const auto r = bench({"soak", "--config", config_, "--actors", "1", "--seconds", "8",
                        "--sample-period", "1", "--json", json});
  ASSERT_EQ(r.status, 0) << r.output;
  const test::Json s = read_json_file(json);
  EXPECT_EQ(s["learner_exit_status"].number, 0);
  EXPECT_GT(s["env_steps"].number, 0);
  ASSERT_EQ(s["processes"].array.size(), 2u);
  for (const test::Json& p : s["processes"].array) {
    EXPECT_GE(p["rss_mib"].array.size(), 4u);
    EXPECT_GT(p["peak_mib"].number, 1.0);
  }
}

}  // namespace
}  // namespace gp
