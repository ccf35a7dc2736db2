#include "model/policy_weights.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace gp {
namespace {

GraphProxConfig small_config() {
  GraphProxConfig c;
  c.layers = 2;
  c.width = 8;
  c.hidden = 16;
  return c;
}

GraphProxNet make_net(uint64_t seed, const GraphProxConfig& c = small_config()) {
  torch::manual_seed(seed);
  return GraphProxNet(c);
}

// Bitwise equality of every parameter and buffer.
bool bit_equal(GraphProxNet& a, GraphProxNet& b) {
  auto pa = a->named_parameters(), pb = b->named_parameters();
  if (pa.size() != pb.size()) return false;
  for (const auto& p : pa) {
    const torch::Tensor x = p.value().contiguous(), y = pb[p.key()].contiguous();
    if (x.sizes() != y.sizes()) return false;
    if (std::memcmp(x.data_ptr(), y.data_ptr(), x.numel() * sizeof(float)) != 0) return false;
  }
  return true;
}

TEST(PolicyWeights, RoundTripThroughTheWireIsBitExact) {
  GraphProxNet a = make_net(1), b = make_net(2);
  ASSERT_FALSE(bit_equal(a, b));
  const graphprox::proto::PolicyWeights w = to_weights(a, 17);
  std::string wire;
  ASSERT_TRUE(w.SerializeToString(&wire));
  graphprox::proto::PolicyWeights back;
  ASSERT_TRUE(back.ParseFromString(wire));
  EXPECT_EQ(back.version(), 17u);
  EXPECT_EQ(back.model().update(), "linear");
  load_weights(back, b);
  EXPECT_TRUE(bit_equal(a, b));
  EXPECT_GT(back.tensors_size(), 0);
}

TEST(PolicyWeights, ModelSettingsRoundTrip) {
  GraphProxConfig c = small_config();
  c.update = MessageUpdate::kGru;
  c.critic = CriticKind::kTeam;
  c.actor_radius = 3;
  const GraphProxConfig back = from_proto(to_proto(c));
  EXPECT_EQ(back.update, MessageUpdate::kGru);
  EXPECT_EQ(back.critic, CriticKind::kTeam);
  EXPECT_EQ(back.actor_radius, 3);
  EXPECT_EQ(back.width, c.width);
  graphprox::proto::GraphProxModel bad = to_proto(c);
  bad.set_update("transformer");
  EXPECT_THROW(from_proto(bad), WeightsError);
}

class BadWeights : public ::testing::Test {
 protected:
  void SetUp() override { good_ = to_weights(source_, 3); }
  // load_weights must reject `w` and leave the target untouched.
  void expect_rejected(const graphprox::proto::PolicyWeights& w, const std::string& reason) {
    GraphProxNet before = make_net(2);
    try {
      load_weights(w, target_);
      ADD_FAILURE() << "accepted weights with " << reason;
    } catch (const WeightsError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
    EXPECT_TRUE(bit_equal(target_, before));
  }
  GraphProxNet source_ = make_net(1);
  GraphProxNet target_ = make_net(2);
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
  auto w = good_;
  w.mutable_model()->set_width(w.model().width() * 2);
  expect_rejected(w, "model settings");
}

}  // namespace
}  // namespace gp
