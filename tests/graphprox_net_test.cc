// GraphProxNet beyond the checks every model passes
// (actor_critic_conformance_test): config validation, shapes and gradients on
// both message-passing paths, dense == sparse (outputs and gradients), the
// automatic choice of path, and the documented network with its parameter
// names. DISABLED_Bench prints the inference and training figures (run with
// --gtest_also_run_disabled_tests).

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

#include "model/intent_windows.h"
#include "model/policy_weights.h"
#include "model_test_inputs.h"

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

const MessagePassing kPaths[] = {MessagePassing::kDense, MessagePassing::kSparse,
                                 MessagePassing::kLocal};

// actor_critic_conformance_test runs the automatic path; these are the
// explicit ones.
TEST_F(GraphProxNetTest, EveryPathGivesShapedOutputsAndReachesEveryParameter) {
  Inputs in(warehouse(20, 20), 3, 7, 1);
  for (const auto& config : all_configs()) {
    GraphProxNet net = make_net(config, 1);
    for (MessagePassing mode : kPaths) {
      net->set_message_passing(mode);
      net->zero_grad();
      const ModelOutput out = net->forward(in.tensors);
      EXPECT_EQ(out.logits.sizes(), torch::IntArrayRef({3, 7, kNumActions}));
      EXPECT_EQ(out.values.sizes(), torch::IntArrayRef({3, 7}));
      EXPECT_TRUE(torch::isfinite(out.logits).all().item<bool>());
      EXPECT_TRUE(torch::isfinite(out.values).all().item<bool>());
      some_loss(out, in.tensors.action_mask).backward();
      for (const auto& p : net->named_parameters()) {
        ASSERT_TRUE(p.value().grad().defined()) << p.key();
        EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0)
            << p.key() << " (" << to_string(config.update) << ", " << to_string(config.critic)
            << ")";
      }
    }
  }
}

void expect_close(const torch::Tensor& a, const torch::Tensor& b, const std::string& what) {
  const double diff = (a - b).abs().max().item<double>();
  EXPECT_LE(diff, 1e-5) << what;
}

// Outputs and parameter gradients of `net` on `in` by each path; the first
// path is the one the others are compared with.
void expect_paths_agree(GraphProxNet& net, const ModelInputs& in,
                        const std::vector<MessagePassing>& paths) {
  std::vector<ModelOutput> outs;
  std::vector<std::vector<torch::Tensor>> grads;
  for (MessagePassing mode : paths) {
    net->set_message_passing(mode);
    net->zero_grad();
    outs.push_back(net->forward(in));
    some_loss(outs.back(), in.action_mask).backward();
    grads.emplace_back();
    for (const auto& p : net->parameters()) grads.back().push_back(p.grad().clone());
  }
  net->set_message_passing(MessagePassing::kAuto);
  const auto names = net->named_parameters().keys();
  for (size_t m = 1; m < paths.size(); ++m) {
    const std::string vs = std::string(to_string(paths[m])) + " vs " + to_string(paths[0]);
    expect_close(outs[m].logits, outs[0].logits, "logits, " + vs);
    expect_close(outs[m].values, outs[0].values, "values, " + vs);
    for (size_t k = 0; k < grads[0].size(); ++k)
      expect_close(grads[m][k], grads[0][k], "gradient of " + names[k] + ", " + vs);
  }
}

TEST_F(GraphProxNetTest, EveryPathAgreesOnOutputsAndGradients) {
  Inputs in(warehouse(20, 20), 3, 16, 7);
  for (const auto& config : all_configs()) {
    SCOPED_TRACE(std::string(to_string(config.update)) + ", " + to_string(config.critic));
    GraphProxNet net = make_net(config, 7);
    expect_paths_agree(net, in.tensors,
                       {MessagePassing::kDense, MessagePassing::kSparse, MessagePassing::kLocal});
  }
}

// The local path computes the floor once and only the rows near robots and
// goals per scene: exact for any depth, for every dynamic channel (direction
// and priority channels too), for a scene with no robot or goal channel set,
// and for robots crowded enough that every row is near one.
TEST_F(GraphProxNetTest, LocalPathIsExactAtEveryDepthAndDensity) {
  FeatureSpec spec;
  spec.direction_channels = true;
  spec.priority = true;
  for (const int layers : {0, 1, 2, 4}) {
    for (const int robots : {2, 12, 60}) {
      SCOPED_TRACE("K = " + std::to_string(layers) + ", " + std::to_string(robots) + " robots");
      Inputs in(warehouse(20, 20), 5, robots, 31 + static_cast<uint32_t>(layers), spec);
      // Scene 2 keeps its robots but loses every robot and goal channel.
      const int64_t c = in.tensors.node.size(1);
      in.tensors.node.narrow(0, 2, 1)
          .narrow(1, kNumStaticNodeChannels, c - kNumStaticNodeChannels)
          .zero_();
      GraphProxConfig config;
      config.layers = layers;
      config.node_channels = in.featuriser.num_node_channels();
      config.robot_features = in.featuriser.num_robot_features();
      GraphProxNet net = make_net(config, 5);
      expect_paths_agree(net, in.tensors, {MessagePassing::kSparse, MessagePassing::kLocal});
    }
  }
}

// Without gradients the local path keeps the floor's embeddings from one
// pass to the next, so one scene with few robots takes it; what it keeps is
// dropped when the floor or a parameter changes.
TEST_F(GraphProxNetTest, LocalPathKeepsTheFloorBetweenPassesWithoutGradients) {
  GraphProxNet net = make_net({}, 21);
  Inputs a(warehouse(40, 40), 1, 4, 21), b(warehouse(40, 40), 1, 4, 22),
      other(warehouse(30, 20), 1, 3, 23);
  torch::NoGradGuard no_grad;
  const auto expect_as_sparse = [&](const Inputs& in, const std::string& what) {
    EXPECT_EQ(net->choose_message_passing(in.tensors), MessagePassing::kLocal) << what;
    const ModelOutput out = net->forward(in.tensors);
    net->set_message_passing(MessagePassing::kSparse);
    const ModelOutput sparse = net->forward(in.tensors);
    net->set_message_passing(MessagePassing::kAuto);
    expect_close(out.logits, sparse.logits, "logits, " + what);
    expect_close(out.values, sparse.values, "values, " + what);
  };
  expect_as_sparse(a, "first pass");
  expect_as_sparse(b, "same floor, other robots");
  expect_as_sparse(other, "another floor");
  expect_as_sparse(a, "back on the first floor");
  for (auto& p : net->parameters()) p.mul_(0.9);
  expect_as_sparse(a, "after the parameters changed");
  // With gradients one scene takes the sparse path (the floor pass would
  // be a whole scene's work again).
  torch::AutoGradMode grad(true);
  EXPECT_EQ(net->choose_message_passing(a.tensors), MessagePassing::kSparse);
}

// Scenes of one forward pass on different floors (their floor channels
// differ): the local path refuses, and the automatic choice does not take it.
TEST_F(GraphProxNetTest, LocalPathNeedsOneFloorPerForwardPass) {
  Inputs in(warehouse(20, 20), 4, 3, 8);
  GraphProxNet net = make_net({}, 8);
  EXPECT_EQ(net->choose_message_passing(in.tensors), MessagePassing::kLocal);
  const int64_t cell = in.tensors.cell_of_node[5].item<int64_t>();
  const int64_t w = in.tensors.node.size(3);
  in.tensors.node[3][kNodeDegree][cell / w][cell % w] = 0.125f;
  EXPECT_EQ(net->choose_message_passing(in.tensors), MessagePassing::kSparse);
  net->set_message_passing(MessagePassing::kLocal);
  EXPECT_THROW(net->forward(in.tensors), c10::Error);
}

// Every map cell free.
std::shared_ptr<const GridMap> open_map(int width, int height) {
  return std::make_shared<const GridMap>(
      width, height, std::vector<Cell>(static_cast<size_t>(width * height), Cell::kFree), "open");
}

TEST_F(GraphProxNetTest, AutoPathIsTheChosenOneAndAgreesWithTheOther) {
  struct Case {
    std::shared_ptr<const GridMap> map;
    int envs;
    bool graph;  // false: the inputs carry no edge_index / cell_of_node
    MessagePassing expected;
  };
  // B = 1: the local path's floor pass is a whole scene's work, so never it.
  const std::vector<Case> cases = {{warehouse(20, 20), 1, true, MessagePassing::kSparse},
                                   {warehouse(20, 20), 4, true, MessagePassing::kLocal},
                                   {open_map(12, 10), 1, true, MessagePassing::kSparse},
                                   {warehouse(20, 20), 3, false, MessagePassing::kDense}};
  for (const auto& config : all_configs()) {
    GraphProxNet net = make_net(config, 12);
    EXPECT_EQ(net->message_passing(), MessagePassing::kAuto);
    for (const Case& c : cases) {
      SCOPED_TRACE(c.map->name() + ", B = " + std::to_string(c.envs));
      Inputs in(c.map, c.envs, 6, 13);
      ModelInputs without_graph = in.tensors;
      without_graph.edge_index = torch::Tensor();
      without_graph.cell_of_node = torch::Tensor();
      std::vector<ModelOutput> outs;
      const std::vector<MessagePassing> modes = {MessagePassing::kAuto, MessagePassing::kDense,
                                                 MessagePassing::kSparse, MessagePassing::kLocal};
      for (MessagePassing mode : modes) {
        if (mode == MessagePassing::kLocal && !c.graph) continue;
        net->set_message_passing(mode);
        const ModelInputs& auto_in = c.graph ? in.tensors : without_graph;
        const ModelInputs& mode_in = mode == MessagePassing::kAuto ? auto_in : in.tensors;
        EXPECT_EQ(net->choose_message_passing(mode_in),
                  mode == MessagePassing::kAuto ? c.expected : mode);
        outs.push_back(net->forward(mode_in));
      }
      net->set_message_passing(MessagePassing::kAuto);
      for (size_t m = 1; m < outs.size(); ++m) {
        if (modes[m] == c.expected) {
          EXPECT_TRUE(torch::equal(outs[0].logits, outs[m].logits));
          EXPECT_TRUE(torch::equal(outs[0].values, outs[m].values));
        } else {
          expect_close(outs[0].logits, outs[m].logits, "logits");
          expect_close(outs[0].values, outs[m].values, "values");
        }
      }
    }
  }
}

// The network written out from its documentation (graphprox_net.h) with plain
// tensor operations and the state-dict names, as the exporter and the Python
// re-implementation read it: both paths must compute this function.
ModelOutput reference_forward(GraphProxNet& net, const ModelInputs& in) {
  using torch::indexing::Slice;
  const GraphProxConfig& c = net->config();
  const auto p = net->named_parameters();
  const auto linear = [&](const std::string& name, const torch::Tensor& x) {
    const std::string b = name + ".bias";
    return p.contains(b) ? torch::linear(x, p[name + ".weight"], p[b])
                         : torch::linear(x, p[name + ".weight"]);
  };
  const auto mlp = [&](const std::string& name, const torch::Tensor& x) {
    return linear(name + ".4",
                  torch::relu(linear(name + ".2", torch::relu(linear(name + ".0", x)))));
  };
  const int64_t b = in.node.size(0), h = in.node.size(2), w = in.node.size(3);
  const int64_t n = in.robot.size(1), r = c.actor_radius, f = c.width;
  const torch::Tensor mask = in.free_mask.view({1, h, w, 1});
  const auto nbr_sum = [&](const torch::Tensor& x) {  // x [B, H, W, F]
    const torch::Tensor q = torch::constant_pad_nd(x, {0, 0, 1, 1, 1, 1});
    return q.index({Slice(), Slice(0, h), Slice(1, w + 1)}) +
           q.index({Slice(), Slice(2, h + 2), Slice(1, w + 1)}) +
           q.index({Slice(), Slice(1, h + 1), Slice(0, w)}) +
           q.index({Slice(), Slice(1, h + 1), Slice(2, w + 2)});
  };
  const torch::Tensor degree = nbr_sum(mask).clamp_min(1);
  torch::Tensor x = torch::relu(linear("encoder", in.node.permute({0, 2, 3, 1}))) * mask;
  for (int k = 0; k < c.layers; ++k) {
    const std::string name = "layer" + std::to_string(k);
    const torch::Tensor m = nbr_sum(x) / degree;
    if (c.update == MessageUpdate::kLinear) {
      x = torch::relu(linear(name + "_self", x) + linear(name + "_nbr", m)) * mask;
    } else {
      x = torch::gru_cell(m.reshape({-1, f}), x.reshape({-1, f}), p[name + "_gru.weight_ih"],
                          p[name + "_gru.weight_hh"], p[name + "_gru.bias_ih"],
                          p[name + "_gru.bias_hh"])
              .view({b, h, w, f}) *
          mask;
    }
  }
  const torch::Tensor mean = x.sum({1, 2}) / in.free_mask.sum();
  const torch::Tensor max = x.masked_fill(mask == 0, -1e30).amax({1, 2});
  const torch::Tensor padded = torch::constant_pad_nd(x, {0, 0, r, r, r, r});
  std::vector<torch::Tensor> windows, own;
  for (int64_t bb = 0; bb < b; ++bb)
    for (int64_t i = 0; i < n; ++i) {
      const int64_t cell = in.robot_cell[bb][i].item<int64_t>(), y = cell / w, xx = cell % w;
      windows.push_back(
          padded.index({bb, Slice(y, y + 2 * r + 1), Slice(xx, xx + 2 * r + 1)}).reshape({-1}));
      own.push_back(x.index({bb, y, xx}));
    }
  const torch::Tensor window = torch::stack(windows).view({b, n, -1});
  ModelOutput out;
  out.logits = mlp("actor", torch::cat({window, in.robot}, -1))
                   .masked_fill(in.action_mask == 0, kMaskedLogit);
  const torch::Tensor readout = torch::cat({mean, max}, -1);
  if (c.critic == CriticKind::kPerRobot) {
    out.values = mlp("critic", torch::cat({readout.unsqueeze(1).expand({-1, n, -1}),
                                           torch::stack(own).view({b, n, f}), in.robot},
                                          -1))
                     .squeeze(-1);
  } else {
    out.values = mlp("critic", readout).expand({b, n});
  }
  return out;
}

TEST_F(GraphProxNetTest, EveryPathComputesTheDocumentedNetworkWithItsParameterNames) {
  Inputs in(warehouse(20, 20), 2, 9, 14);
  for (const auto& config : all_configs()) {
    SCOPED_TRACE(std::string(to_string(config.update)) + ", " + to_string(config.critic));
    GraphProxNet net = make_net(config, 14);
    std::vector<std::string> names = net->named_parameters().keys();
    std::vector<std::string> expected = {"encoder.weight", "encoder.bias"};
    for (int k = 0; k < config.layers; ++k) {
      const std::string l = "layer" + std::to_string(k);
      if (config.update == MessageUpdate::kLinear) {
        for (const char* s : {"_self.weight", "_self.bias", "_nbr.weight"})
          expected.push_back(l + s);
      } else {
        for (const char* s : {"_gru.weight_ih", "_gru.weight_hh", "_gru.bias_ih", "_gru.bias_hh"})
          expected.push_back(l + s);
      }
    }
    for (const char* head : {"actor", "critic"})
      for (const char* s : {".0.weight", ".0.bias", ".2.weight", ".2.bias", ".4.weight", ".4.bias"})
        expected.push_back(head + std::string(s));
    EXPECT_EQ(names, expected);

    const ModelOutput ref = reference_forward(net, in.tensors);
    for (MessagePassing mode : kPaths) {
      net->set_message_passing(mode);
      const ModelOutput out = net->forward(in.tensors);
      expect_close(out.logits, ref.logits, "logits");
      expect_close(out.values, ref.values, "values");
    }
  }
}

// ------------------------------------------------------------ intent exchange

GraphProxConfig intent_config(const Inputs& in, int rounds) {
  GraphProxConfig c;
  c.node_channels = in.featuriser.num_node_channels();
  c.robot_features = in.featuriser.num_robot_features();
  c.intent_rounds = rounds;
  return c;
}

FeatureSpec priority_features() {
  FeatureSpec spec;
  spec.direction_channels = true;
  spec.priority = true;
  return spec;
}

// A 5x5 open grid, window radius 1 around robot 0 at (2, 2). Robot 1 (east of
// it, lower rank) moves west into robot 0's cell with 0.6 and waits with 0.4;
// robot 2 (two rows up, higher rank) steps south, into the window's top
// centre; robot 3, in the corner, puts all its mass on a move off the grid.
class IntentWindows : public ::testing::Test {
 protected:
  static constexpr int64_t h = 5, w = 5, r = 1, s = 9, n = 4, rf = kRobotTie + 1;
  const std::vector<int64_t> cells = {2 * w + 2, 2 * w + 3, 0 * w + 2, 0};
  std::vector<float> p, robot;
  IntentWindows() : p(n * kNumActions, 0.0f), robot(n * rf, 0.0f) {
    p[0 * kNumActions + kWait] = 1.0f;
    p[1 * kNumActions + kWest] = 0.6f;
    p[1 * kNumActions + kWait] = 0.4f;
    p[2 * kNumActions + kSouth] = 1.0f;
    p[3 * kNumActions + kNorth] = 1.0f;
    robot[0 * rf + kRobotElapsed] = 0.5f;
    robot[1 * rf + kRobotElapsed] = 0.5f;  // ties with robot 0 on elapsed, loses on tie
    robot[1 * rf + kRobotTie] = -0.1f;
    robot[2 * rf + kRobotElapsed] = 0.9f;
  }
};

TEST_F(IntentWindows, CountsTheExpectedArrivalsOfTheOthersByRank) {
  std::vector<float> out(n * 2 * s, -1.0f);
  model_detail::IntentScratch scratch;
  model_detail::intent_windows(p.data(), cells.data(), robot.data(), 1, n, rf, h, w, r, out.data(),
                               scratch);
  std::vector<float> expected0(2 * s, 0.0f);
  expected0[1] = 1.0f;      // robot 2, above: outranks robot 0
  expected0[s + 4] = 0.6f;  // robot 1 into the centre: below robot 0
  expected0[s + 5] = 0.4f;  // robot 1 waiting east of it
  EXPECT_EQ(std::vector<float>(out.begin(), out.begin() + 2 * s), expected0);
  // Robot 1 sees robot 0's wait west of it and robot 2's step north-west of
  // it, both from above; its own wait is not counted.
  std::vector<float> expected1(2 * s, 0.0f);
  expected1[0] = 1.0f;
  expected1[3] = 1.0f;
  EXPECT_EQ(std::vector<float>(out.begin() + 2 * s, out.begin() + 4 * s), expected1);
  float total = 0.0f;
  for (float v : out) total += v;
  // Nothing else: robot 3's move leaves the grid, and robots 2 and 3 have
  // no one else's move in their windows.
  EXPECT_FLOAT_EQ(total, 4.0f);
  // Ties on both features go to the lower index, in a second scene run
  // with the same scratch.
  std::vector<float> tied(n * rf, 0.0f), out2(n * 2 * s, -1.0f);
  model_detail::intent_windows(p.data(), cells.data(), tied.data(), 1, n, rf, h, w, r, out2.data(),
                               scratch);
  EXPECT_EQ(out2[s + 4], 0.6f);      // robot 1 is below robot 0
  EXPECT_EQ(out2[2 * s + 3], 1.0f);  // and robot 0 above robot 1
}

// Committed moves (ranked decoding): a robot that outranks robot 0 counts 1
// on the cell its chosen move ends on, whatever its distribution said; the
// others still count by expectation. With rows, only those robots' rows are
// written, in order; an outranking robot in reach without a move is refused.
TEST_F(IntentWindows, CommittedMovesOfTheRobotsAboveCountWhereTheyEnd) {
  // Robot 2 chose to wait (it had put no mass there), two rows above robot
  // 0: outside its window. Robot 1, below robot 0, has chosen too, but
  // robot 0 reads its expectation.
  const std::vector<int64_t> committed = {-1, kWait, kWait, -1};
  const std::vector<int64_t> rows = {0};
  std::vector<float> out(2 * s, -1.0f);
  model_detail::IntentScratch scratch;
  model_detail::intent_windows(p.data(), cells.data(), robot.data(), 1, n, rf, h, w, r, out.data(),
                               scratch, {committed.data(), rows.data(), 1});
  std::vector<float> expected0(2 * s, 0.0f);
  expected0[s + 4] = 0.6f;
  expected0[s + 5] = 0.4f;
  EXPECT_EQ(std::vector<float>(out.begin(), out.begin() + 2 * s), expected0);
  // Robot 1 is outranked by robot 0, which has no move yet and would end
  // in robot 1's window: refused.
  const std::vector<int64_t> row1 = {1};
  EXPECT_THROW(
      model_detail::intent_windows(p.data(), cells.data(), robot.data(), 1, n, rf, h, w, r,
                                   out.data(), scratch, {committed.data(), row1.data(), 1}),
      std::logic_error);
  // Once robot 0 has chosen to go north, robot 1 reads it on the cell
  // north-west of it (robot 2's wait is outside its window).
  const std::vector<int64_t> both = {kNorth, kWait, kWait, -1};
  model_detail::intent_windows(p.data(), cells.data(), robot.data(), 1, n, rf, h, w, r, out.data(),
                               scratch, {both.data(), row1.data(), 1});
  std::vector<float> expected1(2 * s, 0.0f);
  expected1[0] = 1.0f;
  EXPECT_EQ(std::vector<float>(out.begin(), out.begin() + 2 * s), expected1);
}

// Reservations: the moves of a robot that end on the cell a robot above it
// chose to end on, or swap with such a robot, are reserved; robots below it
// reserve nothing, and a robot above in reach without a move is refused.
TEST_F(IntentWindows, ReservedMovesAreTheCellsAndSwapsOfTheRobotsAbove) {
  // Robot 2 (at (2, 0)) steps south to (2, 1), north of robot 0 at (2, 2).
  const std::vector<int64_t> committed = {-1, kWest, kSouth, kWait};
  const std::vector<int64_t> rows = {0, 1};
  std::vector<uint8_t> reserved(2 * kNumActions, 9);
  model_detail::IntentScratch scratch;
  model_detail::reserved_moves(cells.data(), robot.data(), committed.data(), 1, n, rf, h, w,
                               rows.data(), 1, reserved.data(), scratch);
  EXPECT_EQ(std::vector<uint8_t>(reserved.begin(), reserved.begin() + kNumActions),
            (std::vector<uint8_t>{0, 1, 0, 0, 0}));  // north only
  // Robot 2 one row down, at (2, 1), choosing south onto robot 0's cell:
  // robot 0's wait is reserved, and so is its swap north.
  const std::vector<int64_t> near = {2 * w + 2, 2 * w + 3, 1 * w + 2, 0};
  const std::vector<int64_t> pushed = {kWait, -1, kSouth, kWait};
  model_detail::reserved_moves(near.data(), robot.data(), pushed.data(), 1, n, rf, h, w,
                               rows.data(), 1, reserved.data(), scratch);
  EXPECT_EQ(std::vector<uint8_t>(reserved.begin(), reserved.begin() + kNumActions),
            (std::vector<uint8_t>{1, 1, 0, 0, 0}));
  // Robot 1, east of robot 0 and below it: robot 0 waits on the cell west of
  // it, where robot 2 also ends; its wait and other moves are free.
  const std::vector<int64_t> row1 = {1};
  model_detail::reserved_moves(near.data(), robot.data(), pushed.data(), 1, n, rf, h, w,
                               row1.data(), 1, reserved.data(), scratch);
  EXPECT_EQ(std::vector<uint8_t>(reserved.begin(), reserved.begin() + kNumActions),
            (std::vector<uint8_t>{0, 0, 0, 0, 1}));
  // Robot 0 has not chosen, but outranks robot 1 within reach: refused.
  const std::vector<int64_t> none = {-1, -1, kSouth, kWait};
  EXPECT_THROW(model_detail::reserved_moves(near.data(), robot.data(), none.data(), 1, n, rf, h, w,
                                            row1.data(), 1, reserved.data(), scratch),
               std::logic_error);
}

// Waves: a robot waits for the robots above it within reach, and no longer.
TEST(RankWaves, FollowTheOrderOfRobotsWithinReach) {
  const int64_t h = 1, w = 12, n = 4, rf = kRobotTie + 1;
  // Robots at x = 0, 2, 4 and 11; ranks 3, 2, 1, 0 from the west.
  const std::vector<int64_t> cells = {0, 2, 4, 11};
  std::vector<float> robot(n * rf, 0.0f);
  for (int i = 0; i < n; ++i) robot[i * rf + kRobotElapsed] = static_cast<float>(n - i);
  std::vector<int32_t> wave(n, -1);
  model_detail::IntentScratch scratch;
  EXPECT_EQ(
      model_detail::rank_waves(cells.data(), robot.data(), 1, n, rf, h, w, 2, wave.data(), scratch),
      3);
  EXPECT_EQ(wave, (std::vector<int32_t>{0, 1, 2, 0}));
  // Reach 1: nobody is that close to a robot above it.
  EXPECT_EQ(
      model_detail::rank_waves(cells.data(), robot.data(), 1, n, rf, h, w, 1, wave.data(), scratch),
      1);
  EXPECT_EQ(wave, (std::vector<int32_t>{0, 0, 0, 0}));
}

// A spec with the priority features and `rounds` intent rounds.
ModelSpec intent_spec(const Inputs& in, int rounds) {
  ModelSpec spec;
  spec.features = priority_features();
  spec.graphprox = intent_config(in, rounds);
  return spec;
}

// The correction's last layer starts at 0: a network with intent rounds
// starts as the one without them that it is loaded from, and state_size
// counts its layers.
TEST_F(GraphProxNetTest, IntentRoundsStartAsTheNetworkWithoutThem) {
  Inputs in(warehouse(20, 20), 3, 24, 41, priority_features());
  const ModelSpec plain = intent_spec(in, 0), with = intent_spec(in, 2);
  GraphProxNet a = make_net(plain.graphprox, 41), b = make_net(with.graphprox, 42);
  EXPECT_GT(parameter_count(*b), parameter_count(*a));
  EXPECT_EQ(state_size(with), parameter_count(*b));
  load_network_weights(to_weights(*a, plain, 1), with, *b);
  const ModelOutput oa = a->forward(in.tensors), ob = b->forward(in.tensors);
  EXPECT_TRUE(torch::equal(oa.logits, ob.logits));
  EXPECT_TRUE(torch::equal(oa.values, ob.values));
  // The other way round is not a start: a message with intents does not
  // load into a network without them.
  EXPECT_THROW(load_network_weights(to_weights(*b, with, 1), plain, *a), WeightsError);
}

// The rounds share one set of intent layers, so a network with one round
// loads into one with two: the layers are copied, and the second round
// changes the logits once the correction is trained.
TEST_F(GraphProxNetTest, IntentRoundsLoadIntoANetworkWithMoreRounds) {
  Inputs in(warehouse(20, 20), 3, 24, 41, priority_features());
  const ModelSpec one = intent_spec(in, 1), two = intent_spec(in, 2);
  GraphProxNet a = make_net(one.graphprox, 41), b = make_net(two.graphprox, 42);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : a->named_parameters())
      if (p.key().rfind("intent.4.", 0) == 0) p.value().normal_(0.0, 0.5);
  }
  load_network_weights(to_weights(*a, one, 1), two, *b);
  const auto sa = a->named_parameters(), sb = b->named_parameters();
  ASSERT_EQ(sa.size(), sb.size());
  for (const auto& p : sa) EXPECT_TRUE(torch::equal(p.value(), sb[p.key()])) << p.key();
  const ModelOutput oa = a->forward(in.tensors), ob = b->forward(in.tensors);
  EXPECT_TRUE(torch::equal(oa.values, ob.values));
  EXPECT_FALSE(torch::allclose(oa.logits, ob.logits));
  // And back: two rounds load into one.
  GraphProxNet c = make_net(one.graphprox, 43);
  load_network_weights(to_weights(*b, two, 1), one, *c);
  EXPECT_TRUE(torch::equal(c->forward(in.tensors).logits, oa.logits));
}

// Once the correction is trained, every path computes the same logits and
// gradients, the gradients reach the intent layers, and the rounds matter:
// the second round reads the first round's moves.
TEST_F(GraphProxNetTest, IntentRoundsAgreeOnEveryPathAndReachTheirLayers) {
  Inputs in(warehouse(20, 20), 3, 40, 43, priority_features());
  GraphProxNet one = make_net(intent_config(in, 1), 43), two = make_net(intent_config(in, 2), 43);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : one->named_parameters())
      if (p.key().rfind("intent.4.", 0) == 0) p.value().normal_(0.0, 0.5);
    for (size_t k = 0; k < one->parameters().size(); ++k)
      two->parameters()[k].copy_(one->parameters()[k]);
  }
  expect_paths_agree(one, in.tensors,
                     {MessagePassing::kDense, MessagePassing::kSparse, MessagePassing::kLocal});
  one->zero_grad();
  some_loss(one->forward(in.tensors), in.tensors.action_mask).backward();
  for (const auto& p : one->named_parameters()) {
    if (p.key().rfind("intent.", 0) == 0) {
      EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
    }
  }
  const torch::Tensor l1 = one->forward(in.tensors).logits, l2 = two->forward(in.tensors).logits;
  EXPECT_GT((l1 - l2).abs().max().item<double>(), 1e-4);
  EXPECT_TRUE(torch::isfinite(l2).all().item<bool>());
}

// Ranked decoding: the moves a chooser picks wave by wave are the ones the
// network reads back as committed (what the learner does with a chunk), so
// the logits agree; they differ from the simultaneous ones; a network
// without intent exchange hands every robot to the chooser at once.
TEST_F(GraphProxNetTest, RankedDecodingIsWhatCommittedMovesReadBack) {
  Inputs in(warehouse(20, 20), 3, 40, 47, priority_features());
  GraphProxConfig c = intent_config(in, 1);
  c.ranked_intents = true;
  GraphProxNet net = make_net(c, 47);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->named_parameters())
      if (p.key().rfind("intent.4.", 0) == 0) p.value().normal_(0.0, 0.5);
  }
  EXPECT_TRUE(net->ranked());
  torch::NoGradGuard no_grad;
  int calls = 0;
  at::Generator gen = at::detail::createCPUGenerator(5);
  const ActionChooser choose = [&](const torch::Tensor& logits, const int64_t* rows, int64_t count,
                                   int64_t* out) {
    ++calls;
    const torch::Tensor d = torch::multinomial(torch::softmax(logits, -1), 1, false, gen);
    for (int64_t k = 0; k < count; ++k) out[rows[k]] = d.data_ptr<int64_t>()[k];
  };
  const ModelOutput ranked = decide(*net, in.tensors, choose);
  EXPECT_GT(calls, 1);
  ASSERT_TRUE(ranked.actions.defined());
  EXPECT_GE(ranked.actions.min().item<int64_t>(), 0);
  // Chosen moves are legal.
  const torch::Tensor legal =
      in.tensors.action_mask.to(torch::kInt64).gather(2, ranked.actions.unsqueeze(2));
  EXPECT_TRUE(legal.eq(1).all().item<bool>());
  ModelInputs replay = in.tensors;
  replay.committed = ranked.actions;
  for (const MessagePassing mode :
       {MessagePassing::kDense, MessagePassing::kSparse, MessagePassing::kLocal}) {
    net->set_message_passing(mode);
    const ModelOutput back = net->forward(replay);
    EXPECT_LT((back.logits - ranked.logits).abs().max().item<double>(), 1e-4) << to_string(mode);
    EXPECT_TRUE(torch::equal(back.values, net->forward(in.tensors).values));
  }
  EXPECT_GT((net->forward(in.tensors).logits - ranked.logits).abs().max().item<double>(), 1e-4);
  replay.choose = &choose;
  EXPECT_THROW(net->forward(replay), c10::Error);

  GraphProxNet plain = make_net(intent_config(in, 0), 47);
  calls = 0;
  const ModelOutput once = decide(*plain, in.tensors, choose);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(once.actions.sizes(), torch::IntArrayRef({3, 40}));
  EXPECT_FALSE(plain->ranked());
}

// Reserved ranked decoding on a crowded floor: no robot's chosen move ends on
// the cell a robot above it chose, or swaps with one, unless it had no other
// move and waits; the chunk's moves read back as committed with reserve give
// the same logits (what the learner would score), and without reserve the
// same choices do collide.
TEST_F(GraphProxNetTest, ReservedDecodingNeverTakesACellARobotAboveChose) {
  Inputs in(warehouse(12, 12), 2, 60, 53, priority_features());
  GraphProxConfig c = intent_config(in, 1);
  c.ranked_intents = true;
  GraphProxNet net = make_net(c, 53);
  torch::NoGradGuard no_grad;
  at::Generator gen = at::detail::createCPUGenerator(9);
  const ActionChooser choose = [&](const torch::Tensor& logits, const int64_t* rows, int64_t count,
                                   int64_t* out) {
    const torch::Tensor d = torch::multinomial(torch::softmax(logits, -1), 1, false, gen);
    for (int64_t k = 0; k < count; ++k) out[rows[k]] = d.data_ptr<int64_t>()[k];
  };
  const int64_t scenes = 2, n = 60, w = in.tensors.node.size(3);
  const int64_t rf = in.tensors.robot.size(2);
  // Counts the moves that end on, or swap with, the move of a robot above.
  const auto conflicts = [&](const torch::Tensor& actions, int64_t* forced_waits) {
    int64_t count = 0;
    const int64_t* a = actions.data_ptr<int64_t>();
    const int64_t* cell = in.tensors.robot_cell.data_ptr<int64_t>();
    const float* f = in.tensors.robot.contiguous().data_ptr<float>();
    const auto end = [&](int64_t b, int64_t i) {
      const int64_t at = cell[b * n + i], m = a[b * n + i];
      return (at / w + kActionDy[m]) * w + at % w + kActionDx[m];
    };
    for (int64_t b = 0; b < scenes; ++b)
      for (int64_t i = 0; i < n; ++i)
        for (int64_t j = 0; j < n; ++j) {
          if (j == i || !model_detail::outranks(f + b * n * rf, rf, j, i)) continue;
          const bool same = end(b, i) == end(b, j);
          const bool swap =
              a[b * n + i] != kWait && end(b, i) == cell[b * n + j] && end(b, j) == cell[b * n + i];
          if (same && a[b * n + i] == kWait && forced_waits) ++*forced_waits;
          count += same || swap;
        }
    return count;
  };
  ModelInputs reserving = in.tensors;
  reserving.reserve = true;
  int64_t forced = 0;
  const ModelOutput reserved = decide(*net, reserving, choose);
  EXPECT_EQ(conflicts(reserved.actions, &forced), forced);
  ModelInputs replay = reserving;
  replay.committed = reserved.actions;
  EXPECT_LT((net->forward(replay).logits - reserved.logits).abs().max().item<double>(), 1e-4);
  const ModelOutput plain = decide(*net, in.tensors, choose);
  EXPECT_GT(conflicts(plain.actions, nullptr), forced) << "the floor is not crowded enough";
}

// Intent rounds need the priority features, which say who outranks whom.
TEST_F(GraphProxNetTest, IntentConfigNeedsThePriorityFeatures) {
  GraphProxConfig c;
  c.intent_rounds = 1;
  EXPECT_THROW(GraphProxNet{c}, std::invalid_argument);
  c.robot_features = kNumRobotFeatures + kNumPriorityFeatures;
  c.node_channels = kNumBaseNodeChannels + kNumPriorityFeatures;
  EXPECT_NO_THROW(GraphProxNet{c});
  c.intent_rounds = kMaxIntentRounds + 1;
  EXPECT_THROW(GraphProxNet{c}, std::invalid_argument);
  c.intent_rounds = 0;
  c.ranked_intents = true;  // ranked needs a round to rank
  EXPECT_THROW(GraphProxNet{c}, std::invalid_argument);
}

// ------------------------------------------------------------------ figures

// Without the mallopt calls glibc serves every tensor above 128 KB (a 40x40x32
// float embedding is 200 KB) with a fresh mmap and returns it with munmap, and
// the page faults made B=1 inference about 3x slower here. Actors and the
// learner should do the same at startup (or set MALLOC_MMAP_THRESHOLD_).
TEST_F(GraphProxNetTest, DISABLED_Bench) {
  ASSERT_EQ(mallopt(M_MMAP_THRESHOLD, 32 << 20), 1);
  ASSERT_EQ(mallopt(M_TRIM_THRESHOLD, 256 << 20), 1);
  GraphProxNet net = make_net({}, 1);
  std::printf("default model: %lld parameters (graphprox bench model gives the full figures)\n",
              static_cast<long long>(parameter_count(*net)));
  for (const auto& map : {warehouse(40, 40), open_map(40, 40)}) {
    for (MessagePassing mode : kPaths) {
      net->set_message_passing(mode);
      const char* name = to_string(mode);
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
        std::printf("%s %s infer, %d robots, B=1: %.3f ms per step\n", map->name().c_str(), name,
                    robots, 1e3 * seconds_since(t0) / iters);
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
      std::printf("%s %s train 64 envs x 30 robots: %.1f ms per forward+backward, %.0f/s\n",
                  map->name().c_str(), name, 1e3 * s, 64 * 30 / s);
    }
  }
}

}  // namespace
}  // namespace gp
