#pragma once
// Layer builders and input checks shared by the models in common/model (an
// internal header: include it from model .cc files only). Initialisation is
// orthogonal with the given gain and zero bias, the PPO convention.

#include <torch/torch.h>

#include <cmath>
#include <cstdint>

#include "model/actor_critic.h"

namespace gp::model_detail {

inline torch::nn::Linear make_linear(int64_t in, int64_t out, double gain, bool bias = true) {
  torch::nn::Linear linear(torch::nn::LinearOptions(in, out).bias(bias));
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(linear->weight, gain);
  if (bias) linear->bias.zero_();
  return linear;
}

// Linear->hidden->relu->Linear->hidden->relu->Linear->out, orthogonal init with
// gain sqrt(2) on the hidden layers and `head_gain` on the last.
inline torch::nn::Sequential make_mlp(int64_t in, int64_t hidden, int64_t out, double head_gain) {
  const double g = std::sqrt(2.0);
  const auto relu = [] { return torch::nn::ReLU(torch::nn::ReLUOptions(/*inplace=*/true)); };
  return torch::nn::Sequential(make_linear(in, hidden, g), relu(), make_linear(hidden, hidden, g),
                               relu(), make_linear(hidden, out, head_gain));
}

// A 3x3 convolution; the orthogonal init treats the weight as [out, in*3*3].
inline torch::nn::Conv2d make_conv3x3(int64_t in, int64_t out, int64_t stride, int64_t padding,
                                      double gain) {
  torch::nn::Conv2d conv(torch::nn::Conv2dOptions(in, out, 3).stride(stride).padding(padding));
  torch::NoGradGuard no_grad;
  torch::nn::init::orthogonal_(conv->weight, gain);
  conv->bias.zero_();
  return conv;
}

// Throws c10::Error unless node is [B, C, H, W] with C = node_channels, robot
// [B, N, R] with R = robot_features, action_mask [B, N, 5] and robot_cell
// [B, N], and committed, if given, int64 [B, N] without choose.
inline void check_inputs(const ModelInputs& in, int64_t node_channels, int64_t robot_features) {
  TORCH_CHECK(in.node.dim() == 4 && in.node.size(1) == node_channels, "node must be [B, ",
              node_channels, ", H, W], got ", in.node.sizes());
  const int64_t b = in.node.size(0);
  TORCH_CHECK(in.robot.dim() == 3 && in.robot.size(0) == b && in.robot.size(2) == robot_features,
              "robot must be [B, N, ", robot_features, "], got ", in.robot.sizes());
  const int64_t n = in.robot.size(1);
  TORCH_CHECK(in.action_mask.sizes() == torch::IntArrayRef({b, n, kNumActions}),
              "action_mask must be [B, N, 5], got ", in.action_mask.sizes());
  TORCH_CHECK(in.robot_cell.sizes() == torch::IntArrayRef({b, n}),
              "robot_cell must be [B, N], got ", in.robot_cell.sizes());
  TORCH_CHECK(!in.committed.defined() || (in.committed.sizes() == torch::IntArrayRef({b, n}) &&
                                          in.committed.scalar_type() == torch::kInt64),
              "committed must be int64 [B, N], got ", in.committed.sizes());
  TORCH_CHECK(!(in.committed.defined() && in.choose), "committed and choose exclude each other");
}

}  // namespace gp::model_detail
