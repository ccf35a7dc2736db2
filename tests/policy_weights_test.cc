// PolicyWeights: bit-exact round trips of both networks (load_weights into an
// existing network, model_from_weights building one), the model spec carried
// with them, and every kind of bad message rejected with the target untouched.

#include "model/policy_weights.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "model/graphprox_net.h"
#include "model/make_model.h"
#include "model/mappo_cnn.h"
#include "model_test_inputs.h"
#include "modelspec/model_proto.h"

namespace gp {
namespace {

ModelSpec graphprox_spec() {
  ModelSpec s;
  s.graphprox.layers = 2;
  s.graphprox.width = 8;
  s.graphprox.hidden = 16;
  return s;
}

ModelSpec mappo_spec() {
  ModelSpec s;
  s.kind = ModelKind::kMappoCnn;
  s.features.direction_channels = true;
  s.features.max_distance = 50;
  s.mappo_cnn.node_channels = node_channels_for(s.features);
  s.mappo_cnn.window_radius = 3;
  s.mappo_cnn.channels = 8;
  s.mappo_cnn.hidden = 16;
  return s;
}

// Both new feature options: R = 12, C = 10.
ModelSpec graphprox_priority_spec() {
  ModelSpec s = graphprox_spec();
  s.features.priority = true;
  s.features.scale_free = true;
  s.derive_widths();
  return s;
}

ModelSpec mappo_priority_spec() {
  ModelSpec s = mappo_spec();
  s.features.priority = true;
  s.derive_widths();
  return s;
}

ActorCritic make_net(uint64_t seed, const ModelSpec& spec) {
  torch::manual_seed(seed);
  return make_model(spec);
}

// Bitwise equality of every parameter and buffer.
bool bit_equal(ActorCriticImpl& a, ActorCriticImpl& b) {
  auto pa = a.named_parameters(), pb = b.named_parameters();
  if (pa.size() != pb.size()) return false;
  for (const auto& p : pa) {
    if (!pb.contains(p.key())) return false;
    const torch::Tensor x = p.value().contiguous(), y = pb[p.key()].contiguous();
    if (x.sizes() != y.sizes()) return false;
    if (std::memcmp(x.data_ptr(), y.data_ptr(), x.numel() * sizeof(float)) != 0) return false;
  }
  return true;
}

graphprox::proto::PolicyWeights through_the_wire(const graphprox::proto::PolicyWeights& w) {
  std::string wire;
  EXPECT_TRUE(w.SerializeToString(&wire));
  graphprox::proto::PolicyWeights back;
  EXPECT_TRUE(back.ParseFromString(wire));
  return back;
}

class PolicyWeightsTest : public ::testing::TestWithParam<ModelSpec> {};

TEST_P(PolicyWeightsTest, RoundTripThroughTheWireIsBitExact) {
  const ModelSpec spec = GetParam();
  ActorCritic a = make_net(1, spec), b = make_net(2, spec);
  ASSERT_FALSE(bit_equal(*a, *b));
  const auto back = through_the_wire(to_weights(*a, spec, 17));
  EXPECT_EQ(back.version(), 17u);
  EXPECT_GT(back.tensors_size(), 0);
  EXPECT_EQ(weights_spec(back), spec);
  load_weights(back, spec, *b);
  EXPECT_TRUE(bit_equal(*a, *b));
}

TEST_P(PolicyWeightsTest, ModelFromWeightsBuildsTheSameNetwork) {
  const ModelSpec spec = GetParam();
  ActorCritic a = make_net(1, spec);
  const LoadedModel loaded = model_from_weights(through_the_wire(to_weights(*a, spec, 3)));
  EXPECT_EQ(loaded.spec, spec);
  ASSERT_NE(loaded.net, nullptr);
  EXPECT_TRUE(bit_equal(*a, *loaded.net));

  torch::set_num_threads(1);
  test::Inputs in(test::warehouse(20, 20), 2, 6, 1, spec.features);
  torch::NoGradGuard no_grad;
  const ModelOutput x = a->forward(in.tensors), y = loaded.net->forward(in.tensors);
  EXPECT_TRUE(torch::equal(x.logits, y.logits));
  EXPECT_TRUE(torch::equal(x.values, y.values));
}

std::string kind_name(const ::testing::TestParamInfo<ModelSpec>& param) {
  return std::string(to_string(param.param.kind)) +
         (param.param.features.priority ? "_priority" : "");
}

INSTANTIATE_TEST_SUITE_P(BothModels, PolicyWeightsTest,
                         ::testing::Values(graphprox_spec(), mappo_spec(),
                                           graphprox_priority_spec(), mappo_priority_spec()),
                         kind_name);

// The new options are written only when on: the specs of older models, and
// so their fingerprints, are what they were; messages without the fields
// read as off.
TEST(PolicyWeights, FeatureOptionsOffLeaveTheSpecAsItWas) {
  const ModelSpec old = graphprox_spec();
  const graphprox::proto::FeatureConfig f = to_proto(old.features);
  EXPECT_FALSE(f.has_scale_free());
  EXPECT_FALSE(f.has_priority());
  const ModelSpec both = graphprox_priority_spec();
  EXPECT_NE(model_fingerprint(both), model_fingerprint(old));
  const auto w = to_weights(*make_net(1, both), both, 1);
  EXPECT_TRUE(w.features().scale_free());
  EXPECT_TRUE(w.features().priority());
  const ModelSpec back = weights_spec(w);
  EXPECT_EQ(back.graphprox.robot_features, kNumRobotFeatures + kNumPriorityFeatures);
  EXPECT_EQ(back.graphprox.node_channels, kNumBaseNodeChannels + kNumPriorityFeatures);
  EXPECT_EQ(back, both);
  // The 12-wide weights named as an 11-wide model do not load.
  auto stripped = w;
  stripped.mutable_features()->clear_priority();
  EXPECT_THROW(model_from_weights(stripped), WeightsError);
  // Where the priorities come from round-trips, and changes the spec.
  EXPECT_FALSE(f.has_pibt_priority());
  ModelSpec pibt = both;
  pibt.features.pibt_priority = true;
  const auto pw = to_weights(*make_net(1, pibt), pibt, 1);
  EXPECT_TRUE(pw.features().pibt_priority());
  EXPECT_EQ(weights_spec(pw), pibt);
  EXPECT_NE(model_fingerprint(pibt), model_fingerprint(both));
  // So do intent rounds, written only when there are some.
  EXPECT_FALSE(to_proto(both.graphprox).has_intent_rounds());
  ModelSpec intents = pibt;
  intents.graphprox.intent_rounds = 1;
  const auto iw = to_weights(*make_net(1, intents), intents, 1);
  EXPECT_EQ(iw.model().intent_rounds(), 1u);
  EXPECT_EQ(weights_spec(iw), intents);
  EXPECT_NE(model_fingerprint(intents), model_fingerprint(pibt));
  EXPECT_EQ(model_from_weights(iw).spec, intents);
  // And the hold on unsafe goals, also written only when on.
  EXPECT_FALSE(pw.features().has_hold_unsafe_goals());
  ModelSpec hold = intents;
  hold.features.hold_unsafe_goals = true;
  const auto hw = to_weights(*make_net(1, hold), hold, 1);
  EXPECT_TRUE(hw.features().hold_unsafe_goals());
  EXPECT_EQ(weights_spec(hw), hold);
  EXPECT_NE(model_fingerprint(hold), model_fingerprint(intents));
  // Its patience likewise, written only when set.
  EXPECT_FALSE(hw.features().has_hold_patience());
  ModelSpec patient = hold;
  patient.features.hold_patience = 12;
  const auto tw = to_weights(*make_net(1, patient), patient, 1);
  EXPECT_EQ(tw.features().hold_patience(), 12u);
  EXPECT_EQ(weights_spec(tw), patient);
  EXPECT_NE(model_fingerprint(patient), model_fingerprint(hold));
  ModelSpec impatient = patient;
  impatient.features.hold_unsafe_goals = false;
  EXPECT_THROW(validate(impatient), std::invalid_argument);
  // And the protected robot's stall limit.
  EXPECT_FALSE(tw.features().has_hold_protected_stall());
  ModelSpec watching = hold;
  watching.features.hold_protected_stall = 24;
  const auto sw = to_weights(*make_net(1, watching), watching, 1);
  EXPECT_EQ(sw.features().hold_protected_stall(), 24u);
  EXPECT_EQ(weights_spec(sw), watching);
  EXPECT_NE(model_fingerprint(watching), model_fingerprint(hold));
  watching.features.hold_unsafe_goals = false;
  EXPECT_THROW(validate(watching), std::invalid_argument);
  watching.features.hold_unsafe_goals = true;
  watching.features.hold_protected_stall = -1;
  EXPECT_THROW(validate(watching), std::invalid_argument);
  // And which holds the limits let go, written only when in the way only.
  EXPECT_FALSE(sw.features().has_hold_release_in_the_way());
  watching.features.hold_protected_stall = 24;
  watching.features.hold_release_in_the_way = true;
  const auto ww = to_weights(*make_net(1, watching), watching, 1);
  EXPECT_TRUE(ww.features().hold_release_in_the_way());
  EXPECT_EQ(weights_spec(ww), watching);
  EXPECT_NE(model_fingerprint(watching), model_fingerprint(hold));
  // Joint arrivals, written only when set; they extend the holds.
  EXPECT_FALSE(ww.features().has_hold_joint_arrivals());
  ModelSpec joint = hold;
  joint.features.hold_joint_arrivals = true;
  const auto jw = to_weights(*make_net(1, joint), joint, 1);
  EXPECT_TRUE(jw.features().hold_joint_arrivals());
  EXPECT_EQ(weights_spec(jw), joint);
  EXPECT_NE(model_fingerprint(joint), model_fingerprint(hold));
  joint.features.hold_unsafe_goals = false;
  EXPECT_THROW(validate(joint), std::invalid_argument);
  watching.features.hold_protected_stall = 0;
  EXPECT_THROW(validate(watching), std::invalid_argument);
  // A network without the hold starts one with it: the features may differ.
  auto held_net = make_net(2, hold);
  load_network_weights(iw, hold, *held_net);
  // A spec whose robot width disagrees with its features is invalid, and
  // mappo_cnn refuses scale_free features.
  ModelSpec wrong = both;
  wrong.graphprox.robot_features = kNumRobotFeatures;
  EXPECT_THROW(validate(wrong), std::invalid_argument);
  ModelSpec mappo = mappo_priority_spec();
  mappo.features.scale_free = true;
  EXPECT_THROW(validate(mappo), std::invalid_argument);
}

TEST(PolicyWeights, GraphProxSettingsStayInFieldTwo) {
  ModelSpec spec = graphprox_spec();
  spec.graphprox.update = MessageUpdate::kGru;
  spec.graphprox.critic = CriticKind::kTeam;
  spec.graphprox.actor_radius = 3;
  const auto w = to_weights(*make_net(1, spec), spec, 1);
  ASSERT_EQ(w.network_case(), graphprox::proto::PolicyWeights::kModel);
  EXPECT_EQ(w.model().update(), "gru");
  EXPECT_EQ(w.model().critic(), "team");
  EXPECT_EQ(w.model().actor_radius(), 3u);
  EXPECT_EQ(weights_spec(w), spec);
}

TEST(PolicyWeights, ToWeightsChecksTheNetworkAgainstTheSpec) {
  const ModelSpec spec = mappo_spec();
  ActorCritic mappo = make_net(1, spec);
  EXPECT_THROW(to_weights(*mappo, graphprox_spec(), 1), WeightsError);
  ModelSpec wider = spec;
  wider.mappo_cnn.channels *= 2;
  EXPECT_THROW(to_weights(*mappo, wider, 1), WeightsError);
}

// load_weights must reject a message and leave the target untouched.
class BadWeights : public ::testing::Test {
 protected:
  void SetUp() override { good_ = to_weights(*source_, spec_, 3); }
  // A message bad in itself: model_from_weights rejects it as well.
  void expect_rejected(const graphprox::proto::PolicyWeights& w, const std::string& reason) {
    expect_not_loaded(w, spec_, *target_, reason);
    EXPECT_THROW(model_from_weights(w), WeightsError) << reason;
  }
  // A good message that does not fit `target`.
  void expect_mismatch(const graphprox::proto::PolicyWeights& w, const ModelSpec& spec,
                       ActorCriticImpl& target, const std::string& reason) {
    expect_not_loaded(w, spec, target, reason);
    EXPECT_NO_THROW(model_from_weights(w)) << reason;
  }
  void expect_not_loaded(const graphprox::proto::PolicyWeights& w, const ModelSpec& spec,
                         ActorCriticImpl& target, const std::string& reason) {
    ActorCritic before = make_net(2, spec);
    ASSERT_TRUE(bit_equal(target, *before));
    try {
      load_weights(w, spec, target);
      ADD_FAILURE() << "accepted weights with " << reason;
    } catch (const WeightsError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
    EXPECT_TRUE(bit_equal(target, *before));
  }
  ModelSpec spec_ = graphprox_spec();
  ActorCritic source_ = make_net(1, spec_);
  ActorCritic target_ = make_net(2, spec_);
  graphprox::proto::PolicyWeights good_;
};

TEST_F(BadWeights, WrongShape) {
  auto w = good_;
  w.mutable_tensors(0)->set_shape(0, w.tensors(0).shape(0) + 1);
  expect_rejected(w, "has shape");
}

TEST_F(BadWeights, WrongByteCount) {
  auto w = good_;
  w.mutable_tensors(1)->mutable_data()->pop_back();
  expect_rejected(w, "bytes");
}

TEST_F(BadWeights, NonFiniteValue) {
  auto w = good_;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(w.mutable_tensors(2)->mutable_data()->data(), &nan, sizeof nan);
  expect_rejected(w, "non-finite");
}

TEST_F(BadWeights, MissingAndDuplicatedTensors) {
  auto missing = good_;
  missing.mutable_tensors()->RemoveLast();
  expect_rejected(missing, "tensors");
  auto renamed = good_;
  renamed.mutable_tensors(0)->set_name("no.such.parameter");
  expect_rejected(renamed, "missing");
  auto twice = good_;
  twice.mutable_tensors(1)->set_name(twice.tensors(0).name());
  expect_rejected(twice, "twice");
}

TEST_F(BadWeights, DifferentModelSettings) {
  auto tampered = good_;  // the tensors no longer fit the settings either
  tampered.mutable_model()->set_width(good_.model().width() * 2);
  expect_rejected(tampered, "model settings differ");
  ModelSpec wider = spec_;
  wider.graphprox.width *= 2;
  expect_mismatch(to_weights(*make_net(1, wider), wider, 1), spec_, *target_,
                  "model settings differ");
}

// Found by fuzz/fuzz_weights: an actor built the network a message named
// before comparing it with its own, so a few bytes made it allocate gigabytes.
TEST_F(BadWeights, AnActorChecksTheNetworkBeforeBuildingIt) {
  auto huge = good_;
  huge.mutable_model()->set_layers(64);
  huge.mutable_model()->set_width(4096);
  huge.mutable_model()->set_hidden(4096);
  huge.mutable_model()->set_actor_radius(32);
  huge.clear_tensors();
  EXPECT_THROW(model_from_weights(huge, spec_), WeightsError);
  ModelSpec other = spec_;
  other.graphprox.hidden += 1;
  EXPECT_THROW(model_from_weights(good_, other), WeightsError);
  const LoadedModel loaded = model_from_weights(good_, spec_);
  EXPECT_EQ(loaded.spec, spec_);
  EXPECT_TRUE(bit_equal(*source_, *loaded.net));
}

TEST(PolicyWeights, StateSizeIsTheBuiltNetworksWithoutBuildingIt) {
  std::vector<ModelSpec> specs = {ModelSpec{}, graphprox_spec(), mappo_spec(),
                                  graphprox_priority_spec(), mappo_priority_spec()};
  ModelSpec gru = graphprox_spec();
  gru.graphprox.update = MessageUpdate::kGru;
  gru.graphprox.critic = CriticKind::kTeam;
  gru.graphprox.actor_radius = 0;
  ModelSpec mappo = mappo_spec();
  mappo.mappo_cnn.conv_layers = 3;
  mappo.mappo_cnn.critic_conv_layers = 1;
  ModelSpec intents = graphprox_priority_spec();
  intents.graphprox.intent_rounds = 3;
  specs.push_back(intents);
  ModelSpec none;
  none.graphprox.layers = 0;
  specs.insert(specs.end(), {gru, mappo, none, [] {
                               ModelSpec m;
                               m.kind = ModelKind::kMappoCnn;
                               return m;
                             }()});
  for (const ModelSpec& spec : specs) {
    const ActorCritic net = make_model(spec);
    int64_t values = 0;
    for (const auto& p : net->named_parameters()) values += p.value().numel();
    for (const auto& b : net->named_buffers()) values += b.value().numel();
    EXPECT_EQ(state_size(spec), values) << to_string(spec.kind);
  }
}

// Building whatever a file names let a few damaged bytes ask for gigabytes;
// the tensors it holds must add up to the network it names first.
TEST_F(BadWeights, AFileNamingAHugeNetworkIsRefusedBeforeItIsBuilt) {
  auto huge = good_;
  huge.mutable_model()->set_layers(64);
  huge.mutable_model()->set_width(4096);
  try {
    model_from_weights(huge);
    FAIL() << "built";
  } catch (const WeightsError& e) {
    EXPECT_NE(std::string(e.what()).find("values, the graphprox network it names has"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(BadWeights, OutOfRangeOrMissingSettings) {
  auto zero = good_;
  zero.mutable_model()->set_width(0);
  expect_rejected(zero, "model.width: must be >= 1, got 0");
  auto huge = good_;
  huge.mutable_model()->set_hidden(1u << 30);
  expect_rejected(huge, "model.hidden: must be <= 4096");
  auto unknown = good_;
  unknown.mutable_model()->set_update("transformer");
  expect_rejected(unknown, "model.update: unknown message update");
  auto absent = good_;
  absent.mutable_model()->clear_layers();
  expect_rejected(absent, "model.layers: required");
  auto channels = good_;
  channels.mutable_model()->set_node_channels(13);
  expect_rejected(channels, "model.node_channels: must be 9");
}

TEST_F(BadWeights, NoNetworkOrNoFeatures) {
  auto none = good_;
  none.clear_model();
  expect_rejected(none, "names no network");
  auto no_features = good_;
  no_features.clear_features();
  expect_rejected(no_features, "features: required");
}

TEST_F(BadWeights, OtherKindOrOtherFeatures) {
  const ModelSpec mappo = mappo_spec();
  const auto mappo_weights = to_weights(*make_net(1, mappo), mappo, 1);
  expect_mismatch(mappo_weights, spec_, *target_,
                  "holds a mappo_cnn network, this one is graphprox");

  ActorCritic mappo_target = make_net(2, mappo);
  auto other_distance = mappo_weights;
  other_distance.mutable_features()->set_max_distance(51);
  expect_mismatch(other_distance, mappo, *mappo_target, "model settings differ");
  auto other_routing = mappo_weights;
  other_routing.mutable_features()->set_route_around_parked(true);
  expect_mismatch(other_routing, mappo, *mappo_target, "model settings differ");
  // Weights written before the field existed read as plain routing.
  auto older = mappo_weights;
  older.mutable_features()->clear_route_around_parked();
  EXPECT_FALSE(model_from_weights(older).spec.features.route_around_parked);
  auto mismatched = mappo_weights;
  mismatched.mutable_features()->set_direction_channels(false);  // 9 channels, the model says 13
  expect_not_loaded(mismatched, mappo, *mappo_target, "mappo_cnn.node_channels: must be 9");
  EXPECT_THROW(model_from_weights(mismatched), WeightsError);
  // The spec the caller passes must describe the target, too.
  EXPECT_THROW(load_weights(mappo_weights, mappo, *target_), WeightsError);
}

}  // namespace
}  // namespace gp
