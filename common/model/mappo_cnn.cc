#include "model/mappo_cnn.h"

#include <cmath>

#include "model/layers.h"

namespace gp {
namespace {

namespace tf = torch::nn::functional;
using model_detail::make_conv3x3;
using model_detail::make_mlp;

// `layers` x (3x3 convolution, relu); the first maps `in` channels to `out`.
torch::nn::Sequential make_conv_stack(int64_t in, int64_t out, int layers, int64_t stride,
                                      int64_t padding) {
  torch::nn::Sequential stack;
  for (int k = 0; k < layers; ++k) {
    stack->push_back(make_conv3x3(k == 0 ? in : out, out, stride, padding, std::sqrt(2.0)));
    stack->push_back(torch::nn::ReLU());
  }
  return stack;
}

}  // namespace

MappoCnnImpl::MappoCnnImpl(const MappoCnnConfig& config) : config_(config) {
  validate(config_);
  const int64_t k = config_.channels;
  const int64_t side = 2 * config_.window_radius + 1 - 2 * config_.conv_layers;
  actor_conv_ = register_module(
      "actor_conv", make_conv_stack(config_.node_channels + 1, k, config_.conv_layers, 1, 0));
  actor_ = register_module("actor", make_mlp(k * side * side + config_.robot_features,
                                             config_.hidden, kNumActions, 0.01));
  critic_conv_ = register_module(
      "critic_conv", make_conv_stack(config_.node_channels, k, config_.critic_conv_layers, 2, 1));
  critic_ =
      register_module("critic", make_mlp(2 * k + config_.robot_features, config_.hidden, 1, 1.0));
}

torch::Tensor MappoCnnImpl::windows_channels_last(const ModelInputs& in) const {
  model_detail::check_inputs(in, config_.node_channels, config_.robot_features);
  const int64_t b = in.node.size(0), c = in.node.size(1), h = in.node.size(2), w = in.node.size(3);
  const int64_t n = in.robot.size(1), r = config_.window_radius, side = 2 * r + 1;
  const int64_t wp = w + 2 * r;
  const torch::Tensor padded =
      tf::pad(in.node.permute({0, 2, 3, 1}).contiguous(), tf::PadFuncOptions({0, 0, r, r, r, r}))
          .reshape({b, (h + 2 * r) * wp, c});
  // Window of robot i: padded rows y..y+2r, columns x..x+2r, row-major.
  const torch::Tensor cell = in.robot_cell;
  const torch::Tensor top_left = torch::div(cell, w, "floor") * wp + cell.remainder(w);
  const torch::Tensor ar = torch::arange(side, cell.options());
  const torch::Tensor offsets = (ar.unsqueeze(1) * wp + ar.unsqueeze(0)).reshape({-1});
  const torch::Tensor index = (top_left.unsqueeze(-1) + offsets).reshape({b, n * side * side});
  const torch::Tensor window =
      padded.gather(1, index.unsqueeze(-1).expand({-1, -1, c})).reshape({b, n, side * side, c});

  // The goal offset features are (gx - x) / W and (gy - y) / H: exact integers
  // after scaling back and rounding.
  const torch::Tensor dx =
      (in.robot.select(2, kRobotGoalDx) * static_cast<double>(w)).round().to(torch::kInt64);
  const torch::Tensor dy =
      (in.robot.select(2, kRobotGoalDy) * static_cast<double>(h)).round().to(torch::kInt64);
  const torch::Tensor inside = (dx.abs() <= r).logical_and(dy.abs() <= r);
  const torch::Tensor goal_index = ((dy + r) * side + dx + r).clamp(0, side * side - 1);
  const torch::Tensor goal_plane =
      torch::zeros({b, n, side * side}, window.options())
          .scatter_(2, goal_index.unsqueeze(-1), inside.to(window.scalar_type()).unsqueeze(-1));
  return torch::cat({window, goal_plane.unsqueeze(-1)}, -1).view({b * n, side, side, c + 1});
}

torch::Tensor MappoCnnImpl::actor_windows(const ModelInputs& in) const {
  const int64_t b = in.node.size(0), n = in.robot.size(1), side = 2 * config_.window_radius + 1;
  return windows_channels_last(in).view({b, n, side, side, -1}).permute({0, 1, 4, 2, 3});
}

ModelOutput MappoCnnImpl::forward(const ModelInputs& in) {
  const torch::Tensor windows = windows_channels_last(in).permute({0, 3, 1, 2});
  const int64_t b = in.node.size(0), n = in.robot.size(1);
  const torch::Tensor code = actor_conv_->forward(windows).reshape({b, n, -1});
  ModelOutput out;
  out.logits = actor_->forward(torch::cat({code, in.robot}, -1))
                   .masked_fill(in.action_mask == 0, kMaskedLogit);
  const torch::Tensor grid = critic_conv_->forward(in.node);  // [B, K, H', W']
  const torch::Tensor readout = torch::cat({grid.mean({2, 3}), grid.amax({2, 3})}, -1);
  const torch::Tensor state = torch::cat({readout.unsqueeze(1).expand({-1, n, -1}), in.robot}, -1);
  out.values = critic_->forward(state).squeeze(-1);
  return out;
}

}  // namespace gp
