#pragma once
// What every trainable policy is to the actors and the learner: a module that
// maps one batch of featuriser output to per-robot action logits and values.
// The GraphProx GNN (graphprox_net.h) and the vanilla MAPPO CNN baseline both
// implement it, so rollout, PPO and export do not depend on which one a
// config picks.

#include <torch/torch.h>

#include <memory>

#include "features/feature_batch.h"
#include "features/map_tensors.h"

namespace gp {

// The logit given to illegal actions: softmax gives them exactly 0 in float32
// while log-probabilities stay finite.
inline constexpr float kMaskedLogit = -1e9f;

// One batch of model inputs. Dense path: node, free_mask, robot, robot_cell,
// action_mask. Sparse path: node, cell_of_node, edge_index, robot, robot_node,
// robot_cell, action_mask.
//   node          float32 [B, C, H, W]   obstacle cells 0
//   free_mask     float32 [H, W]
//   cell_of_node  int64   [V]
//   edge_index    int64   [2, E]          row 0 sources, row 1 targets
//   robot         float32 [B, N, R], R = 11 (12 with FeatureSpec::priority)
//   robot_cell    int64   [B, N]
//   robot_node    int64   [B, N]
//   action_mask   uint8   [B, N, 5]       1 = legal; at least one per robot
struct ModelInputs {
  torch::Tensor node, free_mask, cell_of_node, edge_index;
  torch::Tensor robot, robot_cell, robot_node, action_mask;
};

// Wraps the buffers without a copy (torch::from_blob). The tensors alias
// `batch` and `map`: valid while both live and are not resized; treat them as
// read-only (the model never writes to its inputs).
ModelInputs wrap_inputs(const FeatureBatch& batch, const MapTensors& map);

struct ModelOutput {
  torch::Tensor logits;  // float32 [B, N, 5], kMaskedLogit on illegal actions
  torch::Tensor values;  // float32 [B, N]
};

class ActorCriticImpl : public torch::nn::Module {
 public:
  // Throws c10::Error when the inputs' shapes disagree with each other or
  // with the model's settings.
  virtual ModelOutput forward(const ModelInputs& in) = 0;
};
using ActorCritic = std::shared_ptr<ActorCriticImpl>;

}  // namespace gp
