// Every registered actor-critic (model/model_registry.h) through the same
// checks, on each of its registered variants: output shapes, inputs that
// disagree with the model refused, exact-zero probability of illegal actions
// (never sampled), determinism under a seed, gradient flow to every
// parameter, robot-permutation equivariance, and save/load round trips. A
// newly registered model is picked up here with no edit.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "model/make_model.h"
#include "model/model_registry.h"
#include "model_test_inputs.h"
#include "test_support.h"

namespace gp {
namespace {

using test::Inputs;
using test::some_loss;
using test::warehouse;

ActorCritic make_net(const ModelSpec& spec, uint64_t seed) {
  torch::manual_seed(seed);
  return make_model(spec);
}

std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  for (const ModelInfo& m : model_registry()) names.push_back(m.name);
  return names;
}

class ActorCriticConformance : public test::TempDirTest,
                               public ::testing::WithParamInterface<std::string> {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    torch::set_num_threads(1);
    for (const ModelInfo& m : model_registry())
      if (m.name == GetParam()) info_ = &m;
    ASSERT_NE(info_, nullptr);
    variants_ = info_->variants();
    ASSERT_FALSE(variants_.empty());
  }

  const ModelInfo* info_ = nullptr;
  std::vector<ModelSpec> variants_;
};

TEST_P(ActorCriticConformance, VariantsAreValidSpecsOfItsKind) {
  EXPECT_EQ(info_->name, to_string(info_->kind));
  EXPECT_EQ(&model_info(info_->kind), info_);
  EXPECT_FALSE(info_->method.empty());
  EXPECT_FALSE(info_->description.empty());
  for (const ModelSpec& spec : variants_) {
    EXPECT_EQ(spec.kind, info_->kind);
    EXPECT_NO_THROW(validate(spec));
  }
}

TEST_P(ActorCriticConformance, OutputShapes) {
  for (const ModelSpec& spec : variants_) {
    Inputs in(warehouse(20, 20), 3, 7, 1, spec.features);
    const ModelOutput out = make_net(spec, 1)->forward(in.tensors);
    EXPECT_EQ(out.logits.sizes(), torch::IntArrayRef({3, 7, kNumActions}));
    EXPECT_EQ(out.values.sizes(), torch::IntArrayRef({3, 7}));
    EXPECT_TRUE(torch::isfinite(out.logits).all().item<bool>());
    EXPECT_TRUE(torch::isfinite(out.values).all().item<bool>());
  }
}

// A model built for the direction channels, fed inputs without them.
TEST_P(ActorCriticConformance, WrongInputShapesThrow) {
  int refused = 0;
  Inputs in(warehouse(20, 20), 1, 4, 2);
  for (const ModelSpec& spec : variants_) {
    if (spec.node_channels() == kNumBaseNodeChannels) continue;
    EXPECT_THROW(make_net(spec, 1)->forward(in.tensors), c10::Error);
    ++refused;
  }
  EXPECT_GT(refused, 0) << "no variant reads the direction channels";
}

TEST_P(ActorCriticConformance, IllegalActionsHaveProbabilityZeroAndAreNeverSampled) {
  Inputs in(warehouse(20, 20), 4, 20, 3, variants_.front().features);
  const ActorCritic net = make_net(variants_.front(), 3);
  torch::NoGradGuard no_grad;
  const ModelOutput out = net->forward(in.tensors);
  const torch::Tensor probs = torch::softmax(out.logits, -1).reshape({-1, kNumActions});
  const torch::Tensor illegal = (in.tensors.action_mask == 0).reshape({-1, kNumActions});
  ASSERT_GT(illegal.sum().item<int64_t>(), 0) << "the scenes should have illegal moves";
  EXPECT_EQ(probs.masked_select(illegal).abs().max().item<float>(), 0.0f);
  EXPECT_TRUE(torch::allclose(probs.sum(-1), torch::ones({probs.size(0)})));
  EXPECT_TRUE((out.logits.reshape({-1, kNumActions}).masked_select(illegal) == kMaskedLogit)
                  .all()
                  .item<bool>());

  torch::manual_seed(5);
  const torch::Tensor samples = torch::multinomial(probs, 10000, /*replacement=*/true);
  const torch::Tensor legal_of_sample = (~illegal).gather(1, samples);
  EXPECT_TRUE(legal_of_sample.all().item<bool>());
}

TEST_P(ActorCriticConformance, DeterministicUnderSeed) {
  for (const ModelSpec& spec : variants_) {
    Inputs in(warehouse(20, 20), 2, 10, 4, spec.features);
    const ModelOutput oa = make_net(spec, 11)->forward(in.tensors),
                      ob = make_net(spec, 11)->forward(in.tensors),
                      oc = make_net(spec, 12)->forward(in.tensors);
    EXPECT_TRUE(torch::equal(oa.logits, ob.logits));
    EXPECT_TRUE(torch::equal(oa.values, ob.values));
    EXPECT_FALSE(torch::equal(oa.values, oc.values));
    EXPECT_FALSE(torch::equal(oa.logits, oc.logits));
  }
}

TEST_P(ActorCriticConformance, GradientReachesEveryParameter) {
  for (const ModelSpec& spec : variants_) {
    Inputs in(warehouse(20, 20), 2, 10, 5, spec.features);
    const ActorCritic net = make_net(spec, 5);
    some_loss(net->forward(in.tensors), in.tensors.action_mask).backward();
    ASSERT_GT(net->named_parameters().size(), 0u);
    for (const auto& p : net->named_parameters()) {
      ASSERT_TRUE(p.value().grad().defined()) << p.key();
      EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
    }
  }
}

TEST_P(ActorCriticConformance, RenumberingRobotsPermutesTheirOutputs) {
  Inputs in(warehouse(20, 20), 2, 12, 6, variants_.front().features);
  const ActorCritic net = make_net(variants_.front(), 6);
  torch::NoGradGuard no_grad;
  const ModelOutput before = net->forward(in.tensors);
  const torch::Tensor node_before = in.tensors.node.clone();

  const std::vector<int64_t> perm = test::random_permutation(12, 6);
  Inputs permuted(in, perm);
  const ModelOutput after = net->forward(permuted.tensors);
  const torch::Tensor index = torch::tensor(perm);
  EXPECT_TRUE(torch::equal(permuted.tensors.node, node_before));
  EXPECT_FALSE(torch::equal(permuted.tensors.robot, in.tensors.robot));
  EXPECT_TRUE(torch::allclose(after.logits, before.logits.index_select(1, index), 0, 1e-6));
  EXPECT_TRUE(torch::allclose(after.values, before.values.index_select(1, index), 0, 1e-6));
}

TEST_P(ActorCriticConformance, SaveLoadRoundTripGivesIdenticalOutputs) {
  for (const ModelSpec& spec : variants_) {
    Inputs in(warehouse(20, 20), 2, 8, 8, spec.features);
    const ActorCritic saved = make_net(spec, 8), loaded = make_net(spec, 9);
    const std::string file = path("net.pt");
    torch::save(saved, file);
    torch::load(loaded, file);
    const ModelOutput a = saved->forward(in.tensors), b = loaded->forward(in.tensors);
    EXPECT_TRUE(torch::equal(a.logits, b.logits));
    EXPECT_TRUE(torch::equal(a.values, b.values));
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, ActorCriticConformance,
                         ::testing::ValuesIn(registered_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace gp
