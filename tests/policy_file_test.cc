// The exported policy file: C++ round trip, bad files, and the Python
// re-implementations (deploy/python/load_policy.py) of GraphProxNet and the
// MAPPO CNN agreeing with the probe.

#include "model/policy_file.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "features/featuriser.h"
#include "model/graphprox_net.h"
#include "model/make_model.h"
#include "model/policy_weights.h"
#include "run_command.h"
#include "test_maps.h"
#include "test_support.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

const std::string kPython = "/usr/bin/python3";
const std::string kScript = std::string(GRAPHPROX_SOURCE_DIR) + "/deploy/python/load_policy.py";

ModelSpec spec_of(const GraphProxConfig& config) {
  ModelSpec spec;
  spec.graphprox = config;
  return spec;
}

ModelSpec spec_of(const MappoCnnConfig& config, bool direction_channels = false) {
  ModelSpec spec;
  spec.kind = ModelKind::kMappoCnn;
  spec.mappo_cnn = config;
  spec.features.direction_channels = direction_channels;
  return spec;
}

class PolicyFileTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    torch::set_num_threads(1);
    map_ = test::map_from_rows(
        {"..........", ".@@.@@.@@.", "..........", ".@@.@@.@@.", "..........", "...@......"});
  }

  // A policy file for `config` with a probe of two scenes of four robots.
  std::string save(GraphProxConfig config, const std::string& name, uint64_t version = 3) {
    return save(spec_of(config), name, version);
  }

  // The same through the export path: the spec's network (its node channels
  // set from its features), to_weights, make_probe, save_policy_file.
  // `edit` may change the message before it is saved.
  std::string save(ModelSpec spec, const std::string& name, uint64_t version = 3,
                   const std::function<void(graphprox::proto::PolicyWeights&)>& edit = {}) {
    Featuriser featuriser(map_, spec.features);
    spec.graphprox.node_channels = featuriser.num_node_channels();
    spec.mappo_cnn.node_channels = featuriser.num_node_channels();
    torch::manual_seed(7);
    ActorCritic net = make_model(spec);
    const std::vector<int32_t> pos_a = {0, 5, 12, 30}, goal_a = {9, 20, 40, 2};
    const std::vector<int32_t> pos_b = {3, 8, 25, 41}, goal_b = {0, 1, 2, 3};
    const std::vector<uint8_t> done_b = {0, 0, 1, 0};
    SceneView scenes[2] = {{pos_a.data(), goal_a.data(), nullptr, 4},
                           {pos_b.data(), goal_b.data(), done_b.data(), 4}};
    FeatureBatch batch;
    featuriser.featurise(scenes, 2, batch);
    const PolicyProbe probe = make_probe(*net, wrap_inputs(batch, featuriser.map_tensors()));
    graphprox::proto::PolicyWeights weights = to_weights(*net, spec, version);
    if (edit) edit(weights);
    const std::string file = path(name);
    save_policy_file(file, weights, probe);
    return file;
  }

  test::RunResult check(const std::string& file) {
    return test::run_command({kPython, kScript, file, "--check"});
  }

  std::shared_ptr<const GridMap> map_;
};

TEST_F(PolicyFileTest, RoundTripKeepsWeightsAndProbe) {
  const std::string file = save(GraphProxConfig{}, "p.pt", 42);
  const PolicyFile back = load_policy_file(file);
  EXPECT_EQ(back.weights.version(), 42u);
  Featuriser featuriser(map_);
  GraphProxConfig config;
  config.node_channels = featuriser.num_node_channels();
  torch::manual_seed(7);
  GraphProxNet original(config);
  EXPECT_EQ(back.weights.SerializeAsString(),
            to_weights(*original, spec_of(config), 42).SerializeAsString());

  const LoadedModel reloaded = model_from_weights(back.weights);
  torch::NoGradGuard no_grad;
  const ModelOutput out = reloaded.net->forward(back.probe.inputs);
  EXPECT_TRUE(torch::equal(out.logits, back.probe.outputs.logits));
  EXPECT_TRUE(torch::equal(out.values, back.probe.outputs.values));
  EXPECT_EQ(back.probe.inputs.robot.size(0), 2);
  EXPECT_EQ(back.probe.inputs.robot.size(1), 4);
}

TEST_F(PolicyFileTest, TheRecordedDecodingRoundTripsAndOldFilesHaveNone) {
  const std::string file = save(GraphProxConfig{}, "p.pt");
  PolicyFile back = load_policy_file(file);
  ASSERT_TRUE(back.decoding.has_value());
  EXPECT_EQ(*back.decoding, PolicyDecoding{});  // sample at temperature 1
  EXPECT_EQ(back.probe_difference, 0.0);        // the same build reproduces it exactly

  save_policy_file(path("argmax.pt"), back.weights, back.probe, PolicyDecoding{"argmax", 0.5});
  EXPECT_EQ(*load_policy_file(path("argmax.pt")).decoding, (PolicyDecoding{"argmax", 0.5}));
  // Ranked needs a network with intent exchange.
  PolicyDecoding ranked{"sample", 1.0, "ranked"};
  EXPECT_THROW(save_policy_file(path("ranked.pt"), back.weights, back.probe, ranked),
               std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(path("ranked.pt")));
  GraphProxConfig intents;
  intents.intent_rounds = 1;
  ModelSpec spec = spec_of(intents);
  spec.features.priority = true;
  spec.graphprox.robot_features = Featuriser(map_, spec.features).num_robot_features();
  const PolicyFile with_intents = load_policy_file(save(spec, "intents.pt"));
  save_policy_file(path("ranked.pt"), with_intents.weights, with_intents.probe, ranked);
  EXPECT_EQ(*load_policy_file(path("ranked.pt")).decoding, ranked);
  // Reserved is ranked with reservations: the same network, the same rule.
  const PolicyDecoding reserved{"sample", 1.0, "reserved"};
  EXPECT_THROW(save_policy_file(path("reserved.pt"), back.weights, back.probe, reserved),
               std::invalid_argument);
  save_policy_file(path("reserved.pt"), with_intents.weights, with_intents.probe, reserved);
  EXPECT_EQ(*load_policy_file(path("reserved.pt")).decoding, reserved);
  ranked.order = "sideways";
  EXPECT_THROW(save_policy_file(path("bad.pt"), back.weights, back.probe, ranked),
               std::invalid_argument);
  save_policy_file(path("old.pt"), back.weights, back.probe, std::nullopt);
  EXPECT_FALSE(load_policy_file(path("old.pt")).decoding.has_value());
  EXPECT_THROW(
      save_policy_file(path("bad.pt"), back.weights, back.probe, PolicyDecoding{"greedy", 1.0}),
      std::invalid_argument);
}

TEST_F(PolicyFileTest, ARecordedDecodingThatMakesNoSenseIsRefused) {
  const std::string file = save(GraphProxConfig{}, "p.pt");
  const std::string bytes = test::slurp(file);
  c10::impl::GenericDict root =
      torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end())).toGenericDict();
  c10::impl::GenericDict d(c10::StringType::get(), c10::AnyType::get());
  d.insert("mode", std::string("argmax"));
  d.insert("temperature", torch::tensor(0.0, torch::kFloat64));
  root.insert_or_assign("decoding", d);
  const std::vector<char> out = torch::pickle_save(root);
  std::ofstream(path("t0.pt"), std::ios::binary).write(out.data(), out.size());
  const InputError e = test::expect_input_error([&] { load_policy_file(path("t0.pt")); });
  EXPECT_NE(e.reason().find("decoding.temperature"), std::string::npos) << e.what();
  d.insert_or_assign("temperature", torch::tensor(1.0, torch::kFloat64));
  d.insert("order", std::string("backwards"));
  root.insert_or_assign("decoding", d);
  const std::vector<char> order = torch::pickle_save(root);
  std::ofstream(path("order.pt"), std::ios::binary).write(order.data(), order.size());
  const InputError o = test::expect_input_error([&] { load_policy_file(path("order.pt")); });
  EXPECT_NE(o.reason().find("decoding.order"), std::string::npos) << o.what();
  EXPECT_NE(o.reason().find("backwards"), std::string::npos) << o.what();
  // Ranked, for a network without intent exchange.
  d.insert_or_assign("order", std::string("ranked"));
  root.insert_or_assign("decoding", d);
  const std::vector<char> ranked = torch::pickle_save(root);
  std::ofstream(path("ranked.pt"), std::ios::binary).write(ranked.data(), ranked.size());
  const InputError r = test::expect_input_error([&] { load_policy_file(path("ranked.pt")); });
  EXPECT_NE(r.reason().find("needs a graphprox network with intent exchange"), std::string::npos)
      << r.what();
  EXPECT_NE(std::string(r.what()).find(path("ranked.pt")), std::string::npos) << r.what();
}

TEST_F(PolicyFileTest, WritingLeavesNoTemporaryFile) {
  save(GraphProxConfig{}, "p.pt");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "p.pt");
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST_F(PolicyFileTest, BadFilesAreInputErrorsNamingThePath) {
  const InputError missing = test::expect_input_error([&] { load_policy_file(path("nope.pt")); });
  EXPECT_EQ(missing.file(), path("nope.pt"));
  const std::string garbage = write("garbage.pt", "not a zip archive");
  test::expect_input_error([&] { load_policy_file(garbage); });

  // A valid torch archive that is not a policy file.
  c10::Dict<std::string, torch::Tensor> other;
  other.insert("w", torch::ones({2}));
  const std::vector<char> bytes = torch::pickle_save(other);
  std::ofstream(path("other.pt"), std::ios::binary).write(bytes.data(), bytes.size());
  const InputError e = test::expect_input_error([&] { load_policy_file(path("other.pt")); });
  EXPECT_NE(e.reason().find("policy file"), std::string::npos) << e.what();
}

TEST_F(PolicyFileTest, PythonRebuildMatchesTheProbe) {
  GraphProxConfig gru;
  gru.update = MessageUpdate::kGru;
  gru.critic = CriticKind::kTeam;
  gru.actor_radius = 1;
  gru.layers = 2;
  GraphProxConfig deep;
  deep.layers = 5;
  deep.width = 16;
  deep.actor_radius = 3;
  int i = 0;
  for (const GraphProxConfig& config : {GraphProxConfig{}, gru, deep}) {
    const test::RunResult r = check(save(config, "p" + std::to_string(i++) + ".pt"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("max |diff|"), std::string::npos) << r.output;
  }
}

TEST_F(PolicyFileTest, PythonRebuildOfTheMappoCnnMatchesTheProbe) {
  // r = 3 puts some probe goals inside the window and some outside.
  MappoCnnConfig small;
  small.window_radius = 3;
  small.conv_layers = 1;
  small.channels = 8;
  small.critic_conv_layers = 1;
  small.hidden = 16;
  MappoCnnConfig tiny;
  tiny.window_radius = 1;
  tiny.conv_layers = 1;
  tiny.channels = 4;
  tiny.critic_conv_layers = 2;
  tiny.hidden = 8;
  const ModelSpec specs[] = {spec_of(MappoCnnConfig{}), spec_of(small),
                             spec_of(tiny, /*direction_channels=*/true)};
  int i = 0;
  for (const ModelSpec& spec : specs) {
    const test::RunResult r = check(save(spec, "m" + std::to_string(i++) + ".pt"));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("mappo_cnn model"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("max |diff|"), std::string::npos) << r.output;
  }
}

TEST_F(PolicyFileTest, PythonTakesTheDocumentedDefaultsForMissingSettings) {
  // Default configs with every setting left out of the message (and so of the
  // file's "model" dict): the script must fall back to the proto's defaults.
  const auto clear = [](graphprox::proto::PolicyWeights& w) {
    if (w.has_model()) w.mutable_model()->Clear();
    if (w.has_mappo_cnn()) w.mutable_mappo_cnn()->Clear();
    w.mutable_features()->Clear();
  };
  for (const ModelSpec& spec : {spec_of(GraphProxConfig{}), spec_of(MappoCnnConfig{})}) {
    const test::RunResult r = check(save(spec, "defaults.pt", 3, clear));
    EXPECT_EQ(r.status, 0) << r.output;
  }
}

TEST_F(PolicyFileTest, PythonRejectsSettingsThatDoNotFit) {
  MappoCnnConfig config;
  const auto too_many_convs = [](graphprox::proto::PolicyWeights& w) {
    w.mutable_mappo_cnn()->set_conv_layers(9);
  };
  test::RunResult r = check(save(spec_of(config), "convs.pt", 3, too_many_convs));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("conv_layers"), std::string::npos) << r.output;

  // Settings that parse but disagree with the state dict.
  const auto wider = [](graphprox::proto::PolicyWeights& w) {
    w.mutable_mappo_cnn()->set_channels(16);
  };
  r = check(save(spec_of(config), "wider.pt", 3, wider));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("state dict"), std::string::npos) << r.output;
}

TEST_F(PolicyFileTest, PythonCheckFailsWhenTheProbeDisagrees) {
  Featuriser featuriser(map_);
  GraphProxConfig config;
  config.node_channels = featuriser.num_node_channels();
  GraphProxNet net(config);
  const std::vector<int32_t> pos = {0, 5}, goal = {9, 20};
  SceneView scene{pos.data(), goal.data(), nullptr, 2};
  FeatureBatch batch;
  featuriser.featurise(&scene, 1, batch);
  PolicyProbe probe = make_probe(*net, wrap_inputs(batch, featuriser.map_tensors()));
  probe.outputs.values = probe.outputs.values + 1e-3;
  save_policy_file(path("off.pt"), to_weights(*net, spec_of(config), 0), probe);
  const test::RunResult r = check(path("off.pt"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("differs"), std::string::npos) << r.output;
}

TEST_F(PolicyFileTest, PythonRejectsAFileThatIsNotAPolicy) {
  const test::RunResult r = check(write("garbage.pt", "not a zip archive"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("garbage.pt"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace gp
