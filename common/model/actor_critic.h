#pragma once
// What every trainable policy is to the actors and the learner: a module that
// maps one batch of featuriser output to per-robot action logits and values.
// The GraphProx GNN (graphprox_net.h) and the vanilla MAPPO CNN baseline both
// implement it, so rollout, PPO and export do not depend on which one a
// config picks.

#include <torch/torch.h>

#include <functional>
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
//
// Ranked decoding (a network with intent exchange, GraphProxNet): robots
// choose in PIBT's order, each reading the chosen moves of the robots that
// outrank it in its last round instead of their expected moves.
//   committed     int64   [B, N]          optional: the moves chosen (a chunk's
//                                         actions), read that way by every robot
//   choose        optional: the model calls it with the final logits [k, 5]
//                 of robots rows[0..k) (indices b * N + i, ascending), once
//                 per wave of robots that may choose together, and it writes
//                 their moves to actions[rows[t]]; ModelOutput::actions holds
//                 them all afterwards. Models without intent exchange call it
//                 once for every robot (decide()).
//   reserve       with either: a robot may not take a move that ends on the
//                 cell a robot outranking it has chosen to end on, nor swap
//                 with one (its logits there are kMaskedLogit, as PIBT's
//                 robots never take a cell reserved above them); a robot
//                 left with no other move waits (model/intent_windows.h,
//                 reserved_moves)
// Given neither, every robot reads the others' expected moves (simultaneous).
using ActionChooser = std::function<void(const torch::Tensor& logits, const int64_t* rows,
                                         int64_t count, int64_t* actions)>;
struct ModelInputs {
  torch::Tensor node, free_mask, cell_of_node, edge_index;
  torch::Tensor robot, robot_cell, robot_node, action_mask;
  torch::Tensor committed;
  const ActionChooser* choose = nullptr;
  bool reserve = false;
};

// Wraps the buffers without a copy (torch::from_blob). The tensors alias
// `batch` and `map`: valid while both live and are not resized; treat them as
// read-only (the model never writes to its inputs).
ModelInputs wrap_inputs(const FeatureBatch& batch, const MapTensors& map);

struct ModelOutput {
  torch::Tensor logits;   // float32 [B, N, 5], kMaskedLogit on illegal actions
  torch::Tensor values;   // float32 [B, N]
  torch::Tensor actions;  // int64 [B, N], the moves ModelInputs::choose wrote
};

class ActorCriticImpl : public torch::nn::Module {
 public:
  // Throws c10::Error when the inputs' shapes disagree with each other or
  // with the model's settings.
  virtual ModelOutput forward(const ModelInputs& in) = 0;
  // Trained with ranked decoding: actors sample through decide() and the
  // learner scores moves with ModelInputs::committed.
  virtual bool ranked() const { return false; }
  // Trained with reserved decoding as well (ModelInputs::reserve), on both
  // sides.
  virtual bool reserved() const { return false; }
};
using ActorCritic = std::shared_ptr<ActorCriticImpl>;

// Ranked decoding with any model: forward() with `choose`, which a model
// without intent exchange leaves to this function to call once for all
// robots. The output's actions are defined.
ModelOutput decide(ActorCriticImpl& model, ModelInputs in, const ActionChooser& choose);

// Every robot's move chosen at once from logits [B, N, 5]: `choose` is called
// a single time with all B * N rows. Returns int64 [B, N].
torch::Tensor choose_all(const torch::Tensor& logits, const ActionChooser& choose);

}  // namespace gp
