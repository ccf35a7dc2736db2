// `graphprox export` as a user runs it, and the exported file checked by the
// Python loader with Debian's python3-torch.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "checkpoint.pb.h"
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

  // Without --policy a learned method runs the committed policies/<kind>/policy.pt
  // (tests/committed_policies_test.cc); where the folder holds none (here an
  // empty one named by GRAPHPROX_POLICY_DIR) it says what it needs.
  r = test::run_command({"env", "GRAPHPROX_POLICY_DIR=" + path("no-policies"), kBinary, "eval",
                         "--method", "mappo", "--config", kConfig, "--episodes", "1", "--max-steps",
                         "20"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--policy")) << r.output;
  EXPECT_TRUE(contains(r.output, path("no-policies") + "/mappo/policy.pt")) << r.output;

  r = graphprox({"eval", "--method", "mappo", "--policy", "mappo=" + policy, "--config", kConfig,
                 "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, policy)) << r.output;
}

// A learner checkpoint (as learner/checkpoint_store.cc writes it) of the
// weights in `policy`.
std::string write_checkpoint(const std::string& policy, const std::string& out, uint64_t version) {
  const std::string bytes = slurp(policy);
  c10::impl::GenericDict root =
      torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end())).toGenericDict();
  const torch::Tensor blob = root.at("weights_proto").toTensor();
  graphprox::proto::Checkpoint c;
  c.set_run_id("export-test");
  c.set_policy_version(version);
  EXPECT_TRUE(c.mutable_weights()->ParseFromArray(blob.data_ptr(), static_cast<int>(blob.numel())));
  c.mutable_weights()->set_version(version);
  c.set_optimizer(std::string(1000, 'x'));
  std::ofstream(out, std::ios::binary) << c.SerializeAsString();
  return out;
}

TEST_F(ExportTest, ACheckpointExportsAndEvaluates) {
  const std::string policy = path("policy.pt"), ckpt = path("checkpoint-000000000007.pb");
  ASSERT_EQ(graphprox({"export", "--config", kConfig, "--out", policy}).status, 0);
  write_checkpoint(policy, ckpt, 7);
  const std::string out = path("from-ckpt.pt");
  test::RunResult r = graphprox({"export", "--config", kConfig, "--from", ckpt, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "version 7")) << r.output;
  // The same network as the policy it was made from: only the version differs.
  const test::RunResult check = test::run_command({"/usr/bin/python3", kScript, out, "--check"});
  EXPECT_EQ(check.status, 0) << check.output;
  EXPECT_TRUE(contains(check.output, "policy version 7")) << check.output;

  r = graphprox({"eval", "--method", "graphprox", "--policy", ckpt, "--config", kConfig,
                 "--episodes", "1", "--max-steps", "10"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "sample decoding at temperature 1 (the default)")) << r.output;
}

TEST_F(ExportTest, ADamagedCheckpointIsAClearError) {
  const std::string policy = path("policy.pt");
  ASSERT_EQ(graphprox({"export", "--config", kConfig, "--out", policy}).status, 0);
  const std::string whole = slurp(write_checkpoint(policy, path("c.pb"), 3));
  const std::string cut = write("cut.pb", whole.substr(0, whole.size() / 2));
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"export", "--config", kConfig, "--from", cut, "--out",
                                 path("x.pt")},
        std::vector<std::string>{"eval", "--method", "graphprox", "--policy", cut, "--config",
                                 kConfig, "--episodes", "1"}}) {
    const test::RunResult r = graphprox(cmd);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_TRUE(contains(r.output, cut)) << r.output;
    EXPECT_TRUE(contains(r.output, "truncated or damaged")) << r.output;
  }
  graphprox::proto::Checkpoint empty;
  empty.set_run_id("r");
  const std::string no_weights = write("empty.pb", empty.SerializeAsString());
  const test::RunResult r = graphprox({"eval", "--method", "graphprox", "--policy", no_weights,
                                       "--config", kConfig, "--episodes", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "holds no policy weights")) << r.output;
}

TEST_F(ExportTest, WritesAStateDictAndMetadataBesideThePolicy) {
  const std::string out = path("policy.pt");
  const test::RunResult r = graphprox({"export", "--config", kConfig, "--out", out});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string meta = slurp(path("policy.json"));
  EXPECT_TRUE(contains(meta, "\"state_dict\": \"policy.state_dict.pt\"")) << meta;
  EXPECT_TRUE(contains(meta, "\"mode\": \"sample\"")) << meta;
  // Debian's torch 1.13 has the weights_only argument PyTorch 2.6 made the default.
  const test::RunResult load =
      test::run_command({"/usr/bin/python3", "-c",
                         "import sys, torch; d = torch.load(sys.argv[1], weights_only=True); "
                         "print(len(d), 'tensors')",
                         path("policy.state_dict.pt")});
  EXPECT_EQ(load.status, 0) << load.output;
  EXPECT_TRUE(contains(load.output, " tensors")) << load.output;
  const test::RunResult check =
      test::run_command({"/usr/bin/python3", kScript, path("policy.json"), "--check"});
  EXPECT_EQ(check.status, 0) << check.output;
}

TEST_F(ExportTest, EvalTakesTheDecodingThePolicyRecords) {
  // Packaged with argmax recorded: eval then decodes by argmax unless told.
  const std::string run = path("run");
  write("run/config.textproto", slurp(kConfig));
  ASSERT_EQ(graphprox({"export", "--config", kConfig, "--out", run + "/policy.pt"}).status, 0);
  write("run/summary.json", "{}\n");
  write("run/metrics.jsonl", "{\"updates\": 1, \"env_steps\": 10}\n");
  // Ranked needs intent exchange, which this network lacks.
  test::RunResult r =
      graphprox({"package", "--run-dir", run, "--out", path("pkg"), "--policy-order", "ranked"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "error: --policy-order")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path("pkg/policy.pt")));
  r = graphprox({"package", "--run-dir", run, "--out", path("pkg"), "--policy-mode", "argmax"});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<std::string> eval = {
      "eval",     "--method", "graphprox",  "--policy", path("pkg/policy.pt"),
      "--config", kConfig,    "--episodes", "1",        "--max-steps",
      "5"};
  r = graphprox(eval);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "argmax decoding (recorded in the policy file)")) << r.output;
  std::vector<std::string> flagged = eval;
  flagged.insert(flagged.end(), {"--policy-mode", "sample", "--policy-temperature", "0.5"});
  r = graphprox(flagged);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "sample decoding at temperature 0.5 (--policy-mode)")) << r.output;
  // A fresh export records sample at temperature 1.
  r = graphprox({"eval", "--method", "graphprox", "--policy", run + "/policy.pt", "--config",
                 kConfig, "--episodes", "1", "--max-steps", "5"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "sample decoding at temperature 1 (recorded in the policy file)"))
      << r.output;
}

TEST_F(ExportTest, ARankedNetworkRecordsRankedDecodingAndOthersRefuseIt) {
  // A network trained with ranked intents is exported decoding ranked; the
  // flag overrides it; a network without intent exchange refuses ranked.
  write("ranked.textproto", slurp(kConfig) +
                                "model { graphprox { intent_rounds: 1 ranked_intents: true } "
                                "features { priority: true } }\n");
  ASSERT_EQ(
      graphprox({"export", "--config", path("ranked.textproto"), "--out", path("r.pt")}).status, 0);
  const std::vector<std::string> eval = {"eval",       "--method",    "graphprox", "--policy",
                                         path("r.pt"), "--config",    kConfig,     "--episodes",
                                         "1",          "--max-steps", "5"};
  test::RunResult r = graphprox(eval);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(
      contains(r.output, "ranked sample decoding at temperature 1 (recorded in the policy file)"))
      << r.output;
  std::vector<std::string> flagged = eval;
  flagged.insert(flagged.end(), {"--policy-order", "simultaneous"});
  r = graphprox(flagged);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "ranked")) << r.output;

  // Export refuses to record ranked for it, and writes nothing.
  r = graphprox(
      {"export", "--config", kConfig, "--out", path("plain.pt"), "--policy-order", "ranked"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--policy-order")) << r.output;
  EXPECT_TRUE(contains(r.output, "needs a graphprox network with intent exchange")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path("plain.pt")));
  ASSERT_EQ(graphprox({"export", "--config", kConfig, "--out", path("plain.pt")}).status, 0);
  r = graphprox({"eval", "--method", "graphprox", "--policy", path("plain.pt"), "--config", kConfig,
                 "--episodes", "1", "--max-steps", "5", "--policy-order", "ranked"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "needs a network with intent exchange")) << r.output;
  EXPECT_TRUE(contains(r.output, path("plain.pt"))) << r.output;
}

TEST_F(ExportTest, HoldReleaseIsRecordedInEveryFileAndNeedsAHoldLimit) {
  // --hold-release in-the-way records model.features.hold_release_in_the_way
  // in the policy file and its metadata; "any" takes it off again, "none"
  // the limit itself; a network whose holds have no limit refuses it, and
  // nothing is written.
  write("held.textproto",
        slurp(kConfig) +
            "model { features { priority: true pibt_priority: true hold_unsafe_goals: true "
            "hold_protected_stall: 16 } }\n");
  ASSERT_EQ(graphprox({"export", "--config", path("held.textproto"), "--out", path("h.pt")}).status,
            0);
  test::RunResult r =
      graphprox({"export", "--config", path("held.textproto"), "--from", path("h.pt"), "--out",
                 path("w.pt"), "--hold-release", "in-the-way"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(slurp(path("h.json")), "hold_release_in_the_way"));
  EXPECT_TRUE(contains(slurp(path("w.json")), "\"hold_release_in_the_way\": true"));
  r = graphprox({"eval", "--method", "graphprox", "--policy", path("w.pt"), "--config", kConfig,
                 "--episodes", "1", "--max-steps", "5"});
  EXPECT_EQ(r.status, 0) << r.output;
  r = graphprox({"export", "--config", path("held.textproto"), "--from", path("w.pt"), "--out",
                 path("a.pt"), "--hold-release", "any"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(slurp(path("a.json")), "hold_release_in_the_way"));
  r = graphprox({"export", "--config", path("held.textproto"), "--from", path("a.pt"), "--out",
                 path("t.pt"), "--hold-release", "trapped"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(contains(slurp(path("t.json")), "\"hold_release_when_trapped\": true"));
  EXPECT_FALSE(contains(slurp(path("t.json")), "hold_release_in_the_way"));
  // "none" takes the limit off: the holds last as long as PIBT's.
  EXPECT_TRUE(contains(slurp(path("a.json")), "\"hold_protected_stall\": 16"));
  r = graphprox({"export", "--config", path("held.textproto"), "--from", path("a.pt"), "--out",
                 path("none.pt"), "--hold-release", "none"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(slurp(path("none.json")), "hold_protected_stall"));
  EXPECT_TRUE(contains(slurp(path("none.json")), "\"hold_unsafe_goals\": true"));

  r = graphprox(
      {"export", "--config", kConfig, "--out", path("n.pt"), "--hold-release", "in-the-way"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--hold-release")) << r.output;
  EXPECT_TRUE(contains(r.output, "needs features.hold_patience or features.hold_protected_stall"))
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(path("n.pt")));
}

TEST_F(ExportTest, JointArrivalsAreRecordedAndNeedTheHold) {
  // --joint-arrivals hold records model.features.hold_joint_arrivals, which
  // eval then decodes with; "allow" takes it off again; a network without
  // the goal rule's holds refuses it, and nothing is written.
  write("held.textproto",
        slurp(kConfig) +
            "model { features { priority: true pibt_priority: true hold_unsafe_goals: true } }\n");
  ASSERT_EQ(graphprox({"export", "--config", path("held.textproto"), "--out", path("h.pt")}).status,
            0);
  test::RunResult r = graphprox({"export", "--config", path("held.textproto"), "--from",
                                 path("h.pt"), "--out", path("j.pt"), "--joint-arrivals", "hold"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(slurp(path("h.json")), "hold_joint_arrivals"));
  EXPECT_TRUE(contains(slurp(path("j.json")), "\"hold_joint_arrivals\": true"));
  r = graphprox({"eval", "--method", "graphprox", "--policy", path("j.pt"), "--config", kConfig,
                 "--episodes", "2", "--max-steps", "40"});
  EXPECT_EQ(r.status, 0) << r.output;
  r = graphprox({"export", "--config", path("held.textproto"), "--from", path("j.pt"), "--out",
                 path("a.pt"), "--joint-arrivals", "allow"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(contains(slurp(path("a.json")), "hold_joint_arrivals"));

  r = graphprox({"export", "--config", kConfig, "--out", path("n.pt"), "--joint-arrivals", "hold"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "--joint-arrivals")) << r.output;
  EXPECT_TRUE(contains(r.output, "needs features.hold_unsafe_goals")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(path("n.pt")));
}

}  // namespace
}  // namespace gp
