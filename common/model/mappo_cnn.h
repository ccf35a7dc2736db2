#pragma once
// The vanilla MAPPO baseline (Yu et al. 2022, "The Surprising Effectiveness of
// PPO in Cooperative Multi-Agent Games"): a CNN actor over each robot's local
// window and a CNN critic over the whole grid, with the same inputs, outputs,
// masking and training pipeline as GraphProxNet, so the two compare fairly.
// Built from a MappoCnnConfig; reads the featuriser's tensors wrapped by
// wrap_inputs() (node, robot, robot_cell, action_mask; no graph structure).
//
//   actor, per robot i (weights shared by all robots):
//     window: the (2r+1)^2 cells of node [B,C,H,W] around its cell (0 outside
//       the map, like an obstacle) (+) an own-goal plane (1 at its goal's cell
//       when the goal is inside the window, from the goal offset features)
//       -> L x (3x3 conv, no padding, relu): C+1 -> K channels, 2r+1 -> 2r+1-2L
//       -> flatten (+) robot[i] (R = 11)
//       -> Linear->H->relu->Linear->H->relu->Linear->5 -> logits, illegal = -1e9
//   critic:
//     node [B,C,H,W] -> M x (3x3 conv, stride 2, padding 1, relu) -> [B,K,H/2^M,W/2^M]
//       -> readout = mean (+) max over all positions [B, 2K]
//       -> per robot: readout (+) robot[i] -> MLP (H) -> value_i
//
// (+) is concatenation. The per-robot value (global code plus the robot's own
// features) is MAPPO's agent-specific global state, as in GraphProxNet's
// per_robot critic. The default 11x11 window (r = 5) is the receptive field of
// GraphProxNet's default actor (radius 2 after 3 message-passing layers).
//
// Size and speed with the defaults on the 40x40 warehouse, one thread
// (mappo_cnn_test DISABLED_Bench, thread CPU time on a shared 2-core machine):
// 148k parameters (GraphProxNet 74k); B = 1 inference for 30 robots about
// 1.0-1.4 ms, as GraphProxNet's; a B = 64 x 30 robots forward + backward about
// 125-140 ms, 1.5-1.7x faster than GraphProxNet's dense path.
//
// Initialisation: orthogonal, gain sqrt(2) for the convolutions and the MLP
// hidden layers, 0.01 for the policy head, 1 for the value head; bias 0.

#include <torch/torch.h>

#include "model/actor_critic.h"
#include "modelspec/mappo_cnn_config.h"

namespace gp {

class MappoCnnImpl : public ActorCriticImpl {
 public:
  // Throws std::invalid_argument for an invalid config (see validate()).
  explicit MappoCnnImpl(const MappoCnnConfig& config);

  // Throws c10::Error when the inputs' shapes disagree with each other or
  // with the config (node channels).
  ModelOutput forward(const ModelInputs& in) override;

  // What the actor's convolutions see: float32 [B, N, C + 1, 2r+1, 2r+1],
  // channel C the own-goal plane. For a robot at (x, y), window row j and
  // column k hold the cell (x - r + k, y - r + j).
  torch::Tensor actor_windows(const ModelInputs& in) const;

  const MappoCnnConfig& config() const { return config_; }

 private:
  // The windows as [B * N, 2r+1, 2r+1, C + 1] (channels last).
  torch::Tensor windows_channels_last(const ModelInputs& in) const;

  MappoCnnConfig config_;
  torch::nn::Sequential actor_conv_{nullptr};
  torch::nn::Sequential actor_{nullptr};
  torch::nn::Sequential critic_conv_{nullptr};
  torch::nn::Sequential critic_{nullptr};
};
TORCH_MODULE(MappoCnn);

}  // namespace gp
