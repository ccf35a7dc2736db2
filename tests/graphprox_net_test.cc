// GraphProxNet: shapes, exact-zero probability of illegal actions (never
// sampled), determinism under a seed, gradient flow to every parameter,
// robot-permutation equivariance, dense == sparse message passing (outputs
// and gradients), and save/load round trips. DISABLED_Bench prints the
// inference and training figures (run with --gtest_also_run_disabled_tests).

#include "model/graphprox_net.h"

#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "model_test_inputs.h"
#include "test_support.h"

namespace gp {
namespace {

using test::Inputs;
using test::seconds_since;
using test::some_loss;
using test::warehouse;

GraphProxNet make_net(const GraphProxConfig& config, uint64_t seed) {
  torch::manual_seed(seed);
  return GraphProxNet(config);
}

GraphProxConfig config_with(MessageUpdate update, CriticKind critic) {
  GraphProxConfig c;
  c.update = update;
  c.critic = critic;
  return c;
}

std::vector<GraphProxConfig> all_configs() {
  return {config_with(MessageUpdate::kLinear, CriticKind::kPerRobot),
          config_with(MessageUpdate::kGru, CriticKind::kPerRobot),
          config_with(MessageUpdate::kLinear, CriticKind::kTeam),
          config_with(MessageUpdate::kGru, CriticKind::kTeam)};
}

class GraphProxNetTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

TEST_F(GraphProxNetTest, ConfigIsValidated) {
  GraphProxConfig c;
  c.width = 0;
  EXPECT_THROW(GraphProxNet{c}, std::invalid_argument);
  c = {};
  c.aggregation = "max";
  EXPECT_THROW(GraphProxNet{c}, std::invalid_argument);
  EXPECT_EQ(parse_message_update("gru"), MessageUpdate::kGru);
  EXPECT_EQ(parse_critic_kind("team"), CriticKind::kTeam);
  EXPECT_THROW(parse_critic_kind("nope"), std::invalid_argument);
}

TEST_F(GraphProxNetTest, OutputShapes) {
  Inputs in(warehouse(20, 20), 3, 7, 1);
  for (const auto& config : all_configs()) {
    GraphProxNet net = make_net(config, 1);
    for (MessagePassing mode : {MessagePassing::kDense, MessagePassing::kSparse}) {
      net->set_message_passing(mode);
      const ModelOutput out = net->forward(in.tensors);
      EXPECT_EQ(out.logits.sizes(), torch::IntArrayRef({3, 7, kNumActions}));
      EXPECT_EQ(out.values.sizes(), torch::IntArrayRef({3, 7}));
      EXPECT_TRUE(torch::isfinite(out.logits).all().item<bool>());
      EXPECT_TRUE(torch::isfinite(out.values).all().item<bool>());
    }
  }
}

TEST_F(GraphProxNetTest, WrongInputShapesThrow) {
  Inputs in(warehouse(20, 20), 1, 4, 2);
  GraphProxConfig c;
  c.node_channels = kNumBaseNodeChannels + kNumDirectionChannels;
  GraphProxNet net = make_net(c, 1);
  EXPECT_THROW(net->forward(in.tensors), c10::Error);
}

TEST_F(GraphProxNetTest, IllegalActionsHaveProbabilityZeroAndAreNeverSampled) {
  Inputs in(warehouse(20, 20), 4, 20, 3);
  GraphProxNet net = make_net({}, 3);
  torch::NoGradGuard no_grad;
  const ModelOutput out = net->forward(in.tensors);
  const torch::Tensor probs = torch::softmax(out.logits, -1).reshape({-1, kNumActions});
  const torch::Tensor illegal = (in.tensors.action_mask == 0).reshape({-1, kNumActions});
  ASSERT_GT(illegal.sum().item<int64_t>(), 0) << "the scenes should have illegal moves";
  EXPECT_EQ(probs.masked_select(illegal).abs().max().item<float>(), 0.0f);
  EXPECT_TRUE(torch::allclose(probs.sum(-1), torch::ones({probs.size(0)})));

  torch::manual_seed(5);
  const torch::Tensor samples = torch::multinomial(probs, 10000, /*replacement=*/true);
  const torch::Tensor legal_of_sample = (~illegal).gather(1, samples);
  EXPECT_TRUE(legal_of_sample.all().item<bool>());
}

TEST_F(GraphProxNetTest, DeterministicUnderSeed) {
  Inputs in(warehouse(20, 20), 2, 10, 4);
  for (const auto& config : all_configs()) {
    GraphProxNet a = make_net(config, 11), b = make_net(config, 11), c = make_net(config, 12);
    const ModelOutput oa = a->forward(in.tensors), ob = b->forward(in.tensors),
                      oc = c->forward(in.tensors);
    EXPECT_TRUE(torch::equal(oa.logits, ob.logits));
    EXPECT_TRUE(torch::equal(oa.values, ob.values));
    EXPECT_FALSE(torch::equal(oa.values, oc.values));
  }
}

TEST_F(GraphProxNetTest, GradientReachesEveryParameter) {
  Inputs in(warehouse(20, 20), 2, 10, 5);
  for (const auto& config : all_configs()) {
    for (MessagePassing mode : {MessagePassing::kDense, MessagePassing::kSparse}) {
      GraphProxNet net = make_net(config, 5);
      net->set_message_passing(mode);
      some_loss(net->forward(in.tensors), in.tensors.action_mask).backward();
      for (const auto& p : net->named_parameters()) {
        ASSERT_TRUE(p.value().grad().defined()) << p.key();
        EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0)
            << p.key() << " (" << to_string(config.update) << ", " << to_string(config.critic)
            << ")";
      }
    }
  }
}

TEST_F(GraphProxNetTest, RenumberingRobotsPermutesTheirOutputs) {
  const auto map = warehouse(20, 20);
  Inputs in(map, 2, 12, 6);
  GraphProxNet net = make_net({}, 6);
  torch::NoGradGuard no_grad;
  const ModelOutput before = net->forward(in.tensors);
  const torch::Tensor node_before = in.tensors.node.clone();

  const std::vector<int64_t> perm = test::random_permutation(12, 6);
  Inputs permuted(in, perm);
  const ModelOutput after = net->forward(permuted.tensors);
  const torch::Tensor index = torch::tensor(perm);
  EXPECT_TRUE(torch::equal(permuted.tensors.node, node_before));
  EXPECT_TRUE(torch::allclose(after.logits, before.logits.index_select(1, index), 0, 1e-6));
  EXPECT_TRUE(torch::allclose(after.values, before.values.index_select(1, index), 0, 1e-6));
}

void expect_close(const torch::Tensor& a, const torch::Tensor& b, const std::string& what) {
  const double diff = (a - b).abs().max().item<double>();
  EXPECT_LE(diff, 1e-5) << what;
}

TEST_F(GraphProxNetTest, DenseAndSparseAgreeOnOutputsAndGradients) {
  Inputs in(warehouse(20, 20), 3, 16, 7);
  for (const auto& config : all_configs()) {
    SCOPED_TRACE(std::string(to_string(config.update)) + ", " + to_string(config.critic));
    GraphProxNet net = make_net(config, 7);
    std::vector<ModelOutput> outs;
    std::vector<std::vector<torch::Tensor>> grads;
    for (MessagePassing mode : {MessagePassing::kDense, MessagePassing::kSparse}) {
      net->set_message_passing(mode);
      net->zero_grad();
      outs.push_back(net->forward(in.tensors));
      some_loss(outs.back(), in.tensors.action_mask).backward();
      grads.emplace_back();
      for (const auto& p : net->parameters()) grads.back().push_back(p.grad().clone());
    }
    expect_close(outs[0].logits, outs[1].logits, "logits");
    expect_close(outs[0].values, outs[1].values, "values");
    const auto names = net->named_parameters().keys();
    for (size_t k = 0; k < grads[0].size(); ++k)
      expect_close(grads[0][k], grads[1][k], "gradient of " + names[k]);
  }
}

class GraphProxNetSaveTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    torch::set_num_threads(1);
  }
};

TEST_F(GraphProxNetSaveTest, SaveLoadRoundTripGivesIdenticalOutputs) {
  Inputs in(warehouse(20, 20), 2, 8, 8);
  for (const auto& config : all_configs()) {
    GraphProxNet saved = make_net(config, 8), loaded = make_net(config, 9);
    const std::string file = path("net.pt");
    torch::save(saved, file);
    torch::load(loaded, file);
    const ModelOutput a = saved->forward(in.tensors), b = loaded->forward(in.tensors);
    EXPECT_TRUE(torch::equal(a.logits, b.logits));
    EXPECT_TRUE(torch::equal(a.values, b.values));
  }
}

// ------------------------------------------------------------------ figures

// Without the mallopt calls glibc serves every tensor above 128 KB (a 40x40x32
// float embedding is 200 KB) with a fresh mmap and returns it with munmap, and
// the page faults made B=1 inference about 3x slower here. Actors and the
// learner should do the same at startup (or set MALLOC_MMAP_THRESHOLD_).
TEST_F(GraphProxNetTest, DISABLED_Bench) {
  ASSERT_EQ(mallopt(M_MMAP_THRESHOLD, 32 << 20), 1);
  ASSERT_EQ(mallopt(M_TRIM_THRESHOLD, 256 << 20), 1);
  const auto map = warehouse(40, 40);
  GraphProxNet net = make_net({}, 1);
  std::printf("default model: %lld parameters\n", static_cast<long long>(parameter_count(*net)));
  for (MessagePassing mode : {MessagePassing::kDense, MessagePassing::kSparse}) {
    net->set_message_passing(mode);
    const char* name = mode == MessagePassing::kDense ? "dense" : "sparse";
    for (int robots : {30, 100}) {
      Inputs in(map, 1, robots, 1);
      torch::NoGradGuard no_grad;
      for (int i = 0; i < 20; ++i) net->forward(in.tensors);
      const int iters = 300;
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < iters; ++i) {
        in.refeaturise();
        net->forward(in.tensors);
      }
      const double both = seconds_since(t0) / iters;
      const auto t1 = std::chrono::steady_clock::now();
      for (int i = 0; i < iters; ++i) in.refeaturise();
      const double feat = seconds_since(t1) / iters;
      std::printf("%s infer 40x40, %d robots, B=1: %.3f ms per step (of which featurise %.3f)\n",
                  name, robots, 1e3 * both, 1e3 * feat);
    }
    Inputs mb(map, 64, 30, 2);
    const int iters = 5;
    some_loss(net->forward(mb.tensors), mb.tensors.action_mask).backward();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < iters; ++i) {
      net->zero_grad();
      some_loss(net->forward(mb.tensors), mb.tensors.action_mask).backward();
    }
    const double s = seconds_since(t0) / iters;
    std::printf(
        "%s train 64 envs x 30 robots: %.1f ms per forward+backward, %.0f "
        "robot-transitions/s\n",
        name, 1e3 * s, 64 * 30 / s);
  }
}

}  // namespace
}  // namespace gp
