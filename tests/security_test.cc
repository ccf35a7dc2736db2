// DDS Security end to end: certificates made by deploy/security/make_security.sh
// into the test's folder, real graphprox processes over real DDS on loopback
// (a domain and a run id of their own per test), and strangers
// (tests/transport_peer.cc) without a certificate or with one of another CA
// that must neither read nor inject anything.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <map>
#include <sstream>

#include "dds_run_fixture.h"
#include "json_reader.h"
#include "run_command.h"
#include "test_support.h"
#include "util/child_process.h"

namespace gp {
namespace {

using gp::test::slurp;

using std::chrono::milliseconds;

using test::kBin;
const std::string kPeer = TRANSPORT_PEER;
const std::string kMakeSecurity =
    std::string(GRAPHPROX_SOURCE_DIR) + "/deploy/security/make_security.sh";

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string last;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) last = line;
  return last;
}

// "listened trajectory=3 weights=1 ..." -> {trajectory: 3, weights: 1, ...}
std::map<std::string, uint64_t> fields(const std::string& line) {
  std::map<std::string, uint64_t> out;
  std::istringstream in(line);
  for (std::string word; in >> word;) {
    const size_t eq = word.find('=');
    if (eq != std::string::npos) out[word.substr(0, eq)] = std::stoull(word.substr(eq + 1));
  }
  return out;
}

class SecurityTest : public test::DdsRunTest {
 protected:
  void SetUp() override {
    test::DdsRunTest::SetUp();
    // The run's CA and identities, and a second CA issuing the same names.
    for (const std::string dir : {"sec", "other"}) {
      const test::RunResult r = test::run_command(
          {"bash", kMakeSecurity, path(dir), "learner", "actor", "monitor", "friend"});
      ASSERT_EQ(r.status, 0) << r.output;
    }
  }

  std::string config(uint64_t budget, const std::string& security_dir) {
    return write("run" + std::to_string(budget) + ".textproto",
                 config_text(budget) + "transport { security { enabled: true dir: \"" +
                     security_dir + "\" identity: \"learner\" } }\n");
  }

  // The environment of a process using `identity` of the run's folder.
  std::vector<std::string> env_as(const std::string& identity) const {
    std::vector<std::string> env = env_;
    env.push_back("GRAPHPROX_SECURITY_IDENTITY=" + identity);
    return env;
  }

  using DdsRunTest::run;
  std::pair<ChildExit, std::string> run(const std::vector<std::string>& argv,
                                        const std::vector<std::string>& env) {
    return DdsRunTest::run(argv, env, milliseconds(120000));
  }

  // The learner's status, read by a secured monitor.
  test::Json status(const std::string& cfg) {
    auto [e, out] = run(
        {kBin + "/graphprox", "monitor", "--config", cfg, "--once", "--json", "--timeout", "30"},
        env_as("monitor"));
    EXPECT_TRUE(e.exited && e.status == 0) << e.describe() << out;
    return test::parse_json(last_line(out));
  }

  // A transport_peer in `mode` for `seconds`; `security` is "" (none) or a
  // make_security.sh folder whose "friend" identity it uses.
  ChildProcess peer(const std::string& mode, const std::string& security, double seconds) {
    std::vector<std::string> argv = {kPeer,       mode,
                                     "--run-id",  run_id_,
                                     "--domain",  std::to_string(domain_),
                                     "--timeout", std::to_string(seconds),
                                     "--period",  "0.05"};
    if (!security.empty()) {
      argv.insert(argv.end(), {"--security-dir", security, "--identity", "friend"});
    }
    return ChildProcess(argv, {env_, "", /*capture_stdout=*/true});
  }

  // The peer's last stdout line once it has ended.
  static std::string result_of(ChildProcess& p) {
    std::string last;
    while (auto line = p.read_line(milliseconds(60000))) last = *line;
    const auto e = p.wait_for(milliseconds(10000));
    EXPECT_TRUE(e && e->exited && e->status == 0) << (e ? e->describe() : "running") << last;
    return last;
  }
};

TEST_F(SecurityTest, TrainingRunsWithSecurityOn) {
  const std::string run_dir = path("run");
  const auto [end, out] = run({kBin + "/graphprox", "train", "--config", config(768, path("sec")),
                               "--actors", "2", "--run-dir", run_dir},
                              env_);
  ASSERT_TRUE(end.exited && end.status == 0) << end.describe() << "\n" << out;
  const test::Json last = test::parse_json(last_line(slurp(run_dir + "/metrics.jsonl")));
  EXPECT_EQ(last["phase"].string, "finished");
  EXPECT_GE(last["env_steps"].number, 768);
  EXPECT_NE(slurp(run_dir + "/logs/learner.log").find("DDS Security on"), std::string::npos);
}

TEST_F(SecurityTest, StrangersNeitherReadNorInject) {
  const std::string cfg = config(1000000, path("sec"));
  const std::string run_dir = path("run");
  // Each process with its own identity: the config names "learner", the
  // environment overrides it for the actor and the monitor.
  ChildProcess learner({kBin + "/graphprox-learner", "--config", cfg, "--run-dir", run_dir},
                       {env_, path("learner.log")});
  ChildProcess actor({kBin + "/graphprox-actor", "--config", cfg, "--actor-id", "7"},
                     {env_as("actor"), path("actor.log")});
  bool trained = false;
  for (int i = 0; i < 60 && !trained; ++i) {
    const test::Json s = status(cfg);
    trained = s["updates"].number >= 1 && s["actors_alive"].number >= 1;
    if (!trained) usleep(500000);
  }
  ASSERT_TRUE(trained) << slurp(path("learner.log")) << slurp(path("actor.log"));

  // While the run publishes, a friend with a certificate of the run's CA
  // hears everything, strangers with none or with one of another CA nothing.
  // (Strangers listen apart from strangers injecting: those would hear each other.)
  const double kSeconds = 6;
  ChildProcess friend_listen = peer("listen", path("sec"), kSeconds);
  ChildProcess plain_listen = peer("listen", "", kSeconds);
  ChildProcess other_listen = peer("listen", path("other"), kSeconds);
  const auto heard = fields(result_of(friend_listen));
  EXPECT_GT(heard.at("trajectory"), 0u);  // the listening method works...
  EXPECT_GT(heard.at("weights"), 0u);
  EXPECT_GT(heard.at("status"), 0u);
  EXPECT_GT(heard.at("heartbeat"), 0u);
  for (ChildProcess* p : {&plain_listen, &other_listen}) {  // ...and strangers hear nothing
    const auto got = fields(result_of(*p));
    EXPECT_EQ(got.at("trajectory"), 0u);
    EXPECT_EQ(got.at("weights"), 0u);
    EXPECT_EQ(got.at("status"), 0u);
    EXPECT_EQ(got.at("heartbeat"), 0u);
  }

  // Strangers inject chunks, weights of version 999999 and a stop; the
  // friend sees no such weights and no reader of the run ever matches them.
  ChildProcess friend_watch = peer("listen", path("sec"), kSeconds);
  ChildProcess plain_inject = peer("inject", "", kSeconds);
  ChildProcess other_inject = peer("inject", path("other"), kSeconds);
  for (ChildProcess* p : {&plain_inject, &other_inject}) {
    const auto sent = fields(result_of(*p));
    EXPECT_GT(sent.at("injected"), 0u);
    EXPECT_EQ(sent.at("matched"), 0u);
  }
  const auto watched = fields(result_of(friend_watch));
  EXPECT_LT(watched.at("weights_version"), 999999u);
  EXPECT_LT(watched.at("actor_version"), 999999u);

  // Nothing injected arrived: the learner dropped nothing but stale chunks
  // (injected ones claim version 999999 and would count as "future"), the
  // actor never took the injected weights or stop and keeps training.
  const test::Json after = status(cfg);
  for (const auto& [reason, count] : after["dropped"].object) {
    EXPECT_EQ(reason, "stale") << count.number;
  }
  EXPECT_LE(heard.at("actor_version"), after["policy_version"].number);
  EXPECT_TRUE(actor.running()) << slurp(path("actor.log"));
  EXPECT_EQ(slurp(path("actor.log")).find("999999"), std::string::npos);

  learner.signal(SIGTERM);
  const auto le = learner.wait_for(milliseconds(60000));
  ASSERT_TRUE(le) << slurp(path("learner.log"));
  EXPECT_TRUE(le->exited && le->status == 0) << le->describe() << slurp(path("learner.log"));
  const auto ae = actor.wait_for(milliseconds(30000));  // the genuine stop reaches the actor
  ASSERT_TRUE(ae) << slurp(path("actor.log"));
  EXPECT_TRUE(ae->exited && ae->status == 0) << ae->describe();
}

// With a CYCLONEDDS_URI config the participant's security properties apply
// just the same: secured peers talk, a plain one finds no reader.
TEST_F(SecurityTest, SecurityWorksWithACycloneddsUriConfig) {
  env_.push_back("CYCLONEDDS_URI=file://" + std::string(GRAPHPROX_SOURCE_DIR) +
                 "/deploy/cyclonedds/loopback.xml");
  const std::string sec = path("sec");
  const std::string domain = std::to_string(domain_);
  ChildProcess receiver({kPeer, "receive-chunks", "--count", "5", "--run-id", run_id_, "--domain",
                         domain, "--timeout", "30", "--security-dir", sec, "--identity", "learner"},
                        {env_, "", /*capture_stdout=*/true});
  const auto [plain, plain_out] = run({kPeer, "send-chunks", "--count", "5", "--run-id", run_id_,
                                       "--domain", domain, "--timeout", "3"},
                                      env_);
  EXPECT_TRUE(plain.exited && plain.status == 1) << plain_out;
  EXPECT_NE(plain_out.find("error no reader"), std::string::npos) << plain_out;
  const auto [sent, sent_out] =
      run({kPeer, "send-chunks", "--count", "5", "--run-id", run_id_, "--domain", domain,
           "--timeout", "20", "--security-dir", sec, "--identity", "actor"},
          env_);
  EXPECT_TRUE(sent.exited && sent.status == 0) << sent_out;
  std::string received;
  while (auto line = receiver.read_line(milliseconds(30000))) {
    if (line->rfind("received", 0) == 0) received = *line;
  }
  EXPECT_EQ(received, "received 5 in_order=1");
}

TEST_F(SecurityTest, BadSecurityFilesAreClearErrors) {
  // A missing identity: an input error naming the config, before anything starts.
  const std::string cfg = config(768, path("sec"));
  const auto [e1, o1] = run({kBin + "/graphprox", "train", "--config", cfg}, env_as("nobody"));
  EXPECT_TRUE(e1.exited && e1.status == 2) << e1.describe() << o1;
  EXPECT_NE(o1.find(cfg), std::string::npos) << o1;
  EXPECT_NE(o1.find("transport.security.identity_certificate"), std::string::npos) << o1;

  // A key that is not a key: DDS refuses the participant, the learner says so.
  std::ofstream(path("sec/identities/learner/key.pem")) << "not a key\n";
  const auto [e2, o2] =
      run({kBin + "/graphprox-learner", "--config", cfg, "--run-dir", path("r")}, env_);
  EXPECT_TRUE(e2.exited && e2.status != 0) << e2.describe() << o2;
  EXPECT_NE(o2.find("DDS Security"), std::string::npos) << o2;
}

}  // namespace
}  // namespace gp
