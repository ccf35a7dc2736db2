#include "model/graphprox_net.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace gp {
namespace {

namespace tf = torch::nn::functional;

torch::nn::Linear make_linear(int64_t in, int64_t out, double gain, bool bias = true) {
  torch::nn::Linear linear(torch::nn::LinearOptions(in, out).bias(bias));
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(linear->weight, gain);
  if (bias) linear->bias.zero_();
  return linear;
}

// Linear->hidden->relu->Linear->hidden->relu->Linear->out, orthogonal init with
// gain sqrt(2) on the hidden layers and `head_gain` on the last.
torch::nn::Sequential make_mlp(int64_t in, int64_t hidden, int64_t out, double head_gain) {
  const double g = std::sqrt(2.0);
  return torch::nn::Sequential(make_linear(in, hidden, g), torch::nn::ReLU(),
                               make_linear(hidden, hidden, g), torch::nn::ReLU(),
                               make_linear(hidden, out, head_gain));
}

// Sum of the 4-neighbours (N, E, S, W) of every cell of a [H, W] plane, zero
// outside the grid.
torch::Tensor neighbour_sum_plane(const torch::Tensor& x) {
  using torch::indexing::Slice;
  const int64_t h = x.size(0), w = x.size(1);
  const torch::Tensor p = tf::pad(x, tf::PadFuncOptions({1, 1, 1, 1}));
  return p.index({Slice(0, h), Slice(1, w + 1)}) + p.index({Slice(2, h + 2), Slice(1, w + 1)}) +
         p.index({Slice(1, h + 1), Slice(0, w)}) + p.index({Slice(1, h + 1), Slice(2, w + 2)});
}

// The same for every channel of x [B, H, W, F], as a depthwise 3x3 convolution
// with a fixed cross-shaped kernel: on the channels-last layout it ran about
// 25x faster (forward + backward, B = 64, 40x40, F = 32) than summing four
// shifted slices, whose backward materialises a padded gradient per slice.
torch::Tensor neighbour_sum_grid(const torch::Tensor& x) {
  const int64_t f = x.size(3);
  const torch::Tensor kernel =
      torch::tensor({0.0f, 1.0f, 0.0f, 1.0f, 0.0f, 1.0f, 0.0f, 1.0f, 0.0f}, x.options())
          .view({1, 1, 3, 3})
          .expand({f, 1, 3, 3});
  return torch::conv2d(x.permute({0, 3, 1, 2}), kernel, {}, 1, 1, 1, f).permute({0, 2, 3, 1});
}

}  // namespace

ModelInputs wrap_inputs(const FeatureBatch& batch, const MapTensors& map) {
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  ModelInputs in;
  in.node = torch::from_blob(const_cast<float*>(batch.node.data()), batch.node_shape(), f32);
  in.robot = torch::from_blob(const_cast<float*>(batch.robot.data()), batch.robot_shape(), f32);
  in.robot_cell = torch::from_blob(const_cast<int64_t*>(batch.robot_cell.data()),
                                   batch.robot_index_shape(), i64);
  in.robot_node = torch::from_blob(const_cast<int64_t*>(batch.robot_node.data()),
                                   batch.robot_index_shape(), i64);
  in.action_mask =
      torch::from_blob(const_cast<uint8_t*>(batch.action_mask.data()), batch.mask_shape(),
                       torch::TensorOptions().dtype(torch::kUInt8));
  in.free_mask =
      torch::from_blob(const_cast<float*>(map.free_mask.data()), {map.height, map.width}, f32);
  in.cell_of_node =
      torch::from_blob(const_cast<int64_t*>(map.cell_of_node.data()), {map.num_nodes}, i64);
  in.edge_index =
      torch::from_blob(const_cast<int64_t*>(map.edge_index.data()), {2, map.num_edges}, i64);
  return in;
}

GraphProxNetImpl::GraphProxNetImpl(const GraphProxConfig& config) : config_(config) {
  validate(config_);
  const int64_t f = config_.width;
  const double g = std::sqrt(2.0);
  encoder_ = register_module("encoder", make_linear(config_.node_channels, f, g));
  for (int k = 0; k < config_.layers; ++k) {
    const std::string name = "layer" + std::to_string(k);
    if (config_.update == MessageUpdate::kLinear) {
      self_.push_back(register_module(name + "_self", make_linear(f, f, g)));
      nbr_.push_back(register_module(name + "_nbr", make_linear(f, f, g, /*bias=*/false)));
    } else {
      torch::nn::GRUCell gru(torch::nn::GRUCellOptions(f, f));
      torch::NoGradGuard no_grad;
      torch::nn::init::orthogonal_(gru->weight_ih, 1.0);
      torch::nn::init::orthogonal_(gru->weight_hh, 1.0);
      gru->bias_ih.zero_();
      gru->bias_hh.zero_();
      gru_.push_back(register_module(name + "_gru", gru));
    }
  }
  const int64_t side = 2 * config_.actor_radius + 1;
  actor_ = register_module(
      "actor", make_mlp(side * side * f + kNumRobotFeatures, config_.hidden, kNumActions, 0.01));
  const int64_t critic_in =
      config_.critic == CriticKind::kPerRobot ? 3 * f + kNumRobotFeatures : 2 * f;
  critic_ = register_module("critic", make_mlp(critic_in, config_.hidden, 1, 1.0));
}

torch::Tensor GraphProxNetImpl::layer(int k, const torch::Tensor& h, const torch::Tensor& m) {
  if (config_.update == MessageUpdate::kLinear)
    return torch::relu(self_[static_cast<size_t>(k)](h) + nbr_[static_cast<size_t>(k)](m));
  const int64_t f = config_.width;
  return gru_[static_cast<size_t>(k)](m.reshape({-1, f}), h.reshape({-1, f})).view(h.sizes());
}

ModelOutput GraphProxNetImpl::forward(const ModelInputs& in) {
  TORCH_CHECK(in.node.dim() == 4 && in.node.size(1) == config_.node_channels, "node must be [B, ",
              config_.node_channels, ", H, W], got ", in.node.sizes());
  const int64_t b = in.node.size(0);
  TORCH_CHECK(in.robot.dim() == 3 && in.robot.size(0) == b && in.robot.size(2) == kNumRobotFeatures,
              "robot must be [B, N, ", kNumRobotFeatures, "], got ", in.robot.sizes());
  const int64_t n = in.robot.size(1);
  TORCH_CHECK(in.action_mask.sizes() == torch::IntArrayRef({b, n, kNumActions}),
              "action_mask must be [B, N, 5], got ", in.action_mask.sizes());
  TORCH_CHECK(in.robot_cell.sizes() == torch::IntArrayRef({b, n}),
              "robot_cell must be [B, N], got ", in.robot_cell.sizes());
  return choose_message_passing(in) == MessagePassing::kDense ? forward_dense(in)
                                                              : forward_sparse(in);
}

MessagePassing GraphProxNetImpl::choose_message_passing(const ModelInputs& in) const {
  if (mode_ != MessagePassing::kAuto) return mode_;
  (void)in;
  return MessagePassing::kDense;
}

ModelOutput GraphProxNetImpl::forward_dense(const ModelInputs& in) {
  const int64_t b = in.node.size(0), h = in.node.size(2), w = in.node.size(3);
  const int64_t f = config_.width, r = config_.actor_radius;
  TORCH_CHECK(in.free_mask.sizes() == torch::IntArrayRef({h, w}), "free_mask must be [H, W]");
  const torch::Tensor mask4 = in.free_mask.view({1, h, w, 1});
  const torch::Tensor degree = neighbour_sum_plane(in.free_mask).clamp_min(1).view({1, h, w, 1});

  torch::Tensor x = torch::relu(encoder_(in.node.permute({0, 2, 3, 1}).contiguous())) * mask4;
  for (int k = 0; k < config_.layers; ++k) x = layer(k, x, neighbour_sum_grid(x) / degree) * mask4;

  const torch::Tensor mean = x.sum({1, 2}) / in.free_mask.sum();
  const torch::Tensor max =
      x.masked_fill(mask4 == 0, -std::numeric_limits<float>::infinity()).amax({1, 2});
  const torch::Tensor own =
      x.reshape({b, h * w, f}).gather(1, in.robot_cell.unsqueeze(-1).expand({-1, -1, f}));
  const torch::Tensor padded =
      tf::pad(x, tf::PadFuncOptions({0, 0, r, r, r, r})).reshape({b, (h + 2 * r) * (w + 2 * r), f});
  return heads(in, padded, own, mean, max);
}

ModelOutput GraphProxNetImpl::forward_sparse(const ModelInputs& in) {
  const int64_t b = in.node.size(0), c = in.node.size(1), h = in.node.size(2), w = in.node.size(3);
  const int64_t f = config_.width, r = config_.actor_radius;
  const int64_t v = in.cell_of_node.size(0);
  TORCH_CHECK(in.edge_index.dim() == 2 && in.edge_index.size(0) == 2, "edge_index must be [2, E]");
  TORCH_CHECK(in.robot_node.sizes() == in.robot_cell.sizes(), "robot_node must be [B, N]");
  const torch::Tensor src = in.edge_index[0], dst = in.edge_index[1];
  const torch::Tensor degree = torch::zeros({v}, in.node.options())
                                   .index_add(0, dst, torch::ones({src.size(0)}, in.node.options()))
                                   .clamp_min(1)
                                   .view({1, v, 1});

  torch::Tensor x = torch::relu(
      encoder_(in.node.reshape({b, c, h * w}).index_select(2, in.cell_of_node).transpose(1, 2)));
  for (int k = 0; k < config_.layers; ++k) {
    const torch::Tensor sum =
        torch::zeros({b, v, f}, x.options()).index_add(1, dst, x.index_select(1, src));
    x = layer(k, x, sum / degree);
  }

  const torch::Tensor mean = x.mean(1);
  const torch::Tensor max = x.amax(1);
  const torch::Tensor own = x.gather(1, in.robot_node.unsqueeze(-1).expand({-1, -1, f}));
  // The padded grid the actor's windows are cut from: node v at (y + r, x + r).
  const int64_t wp = w + 2 * r;
  const torch::Tensor padded_cell =
      (torch::div(in.cell_of_node, w, "floor") + r) * wp + in.cell_of_node.remainder(w) + r;
  const torch::Tensor padded =
      torch::zeros({b, (h + 2 * r) * wp, f}, x.options()).index_add(1, padded_cell, x);
  return heads(in, padded, own, mean, max);
}

ModelOutput GraphProxNetImpl::heads(const ModelInputs& in, const torch::Tensor& padded,
                                    const torch::Tensor& own, const torch::Tensor& mean,
                                    const torch::Tensor& max) {
  const int64_t b = in.robot.size(0), n = in.robot.size(1), w = in.node.size(3);
  const int64_t f = config_.width, r = config_.actor_radius, side = 2 * r + 1, wp = w + 2 * r;
  // Window of robot i: padded rows y..y+2r, columns x..x+2r, row-major.
  const torch::Tensor cell = in.robot_cell;
  const torch::Tensor top_left = torch::div(cell, w, "floor") * wp + cell.remainder(w);
  const torch::Tensor ar = torch::arange(side, cell.options());
  const torch::Tensor offsets = (ar.unsqueeze(1) * wp + ar.unsqueeze(0)).reshape({-1});
  const torch::Tensor index = (top_left.unsqueeze(-1) + offsets).reshape({b, n * side * side});
  const torch::Tensor window =
      padded.gather(1, index.unsqueeze(-1).expand({-1, -1, f})).reshape({b, n, side * side * f});

  ModelOutput out;
  out.logits = actor_->forward(torch::cat({window, in.robot}, -1))
                   .masked_fill(in.action_mask == 0, kMaskedLogit);
  const torch::Tensor readout = torch::cat({mean, max}, -1);  // [B, 2F]
  if (config_.critic == CriticKind::kPerRobot) {
    const torch::Tensor state =
        torch::cat({readout.unsqueeze(1).expand({-1, n, -1}), own, in.robot}, -1);
    out.values = critic_->forward(state).squeeze(-1);
  } else {
    out.values = critic_->forward(readout).expand({b, n});
  }
  return out;
}

int64_t parameter_count(torch::nn::Module& module) {
  int64_t count = 0;
  for (const auto& p : module.parameters()) count += p.numel();
  return count;
}

}  // namespace gp
