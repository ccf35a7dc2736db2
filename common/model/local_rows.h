// The local message-passing path of the GraphProx GNN (graphprox_net.h):
// after K layers, a node's embedding differs from the one it has on the
// empty floor only when a robot or a goal lies within K hops of it. Node
// features split into channels that depend on the floor alone (the first
// kNumStaticNodeChannels) and channels that are 0 away from robots and goals;
// a node where any of the latter is non-zero is a seed. Layer k's embedding
// of node i in scene b can differ from the floor's only when i is within k
// hops of a seed of b (induction on k: h^k_i reads h^{k-1} of i and of its
// in-neighbours, all floor values when every one of them is more than k - 1
// hops away). So the floor's embeddings are computed once per forward pass,
// with no robot on it, and each scene computes only the rows within k hops of
// its seeds at layer k: exact, not an approximation. Internal to common/model.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "model/graph_ops.h"

namespace gp::model_detail {

// The rows of the local path for B scenes: the (scene, node) pairs within K
// hops of the scene's seeds, ordered by hop distance d (then scene, node), so
// that the rows layer k updates (d <= k) are a prefix of the table.
struct LocalRows {
  int64_t batch = 0, nodes = 0;
  std::vector<int64_t> level_end;  // [K + 1]: rows with d <= k
  torch::Tensor scene, node;       // int64 [rows]
  torch::Tensor row_of;            // int64 [B, V]: the row of (b, i), -1 if d > K
  int64_t rows() const { return level_end.empty() ? 0 : level_end.back(); }
};

// seed: uint8 [B, V], 1 where the scene's features differ from the floor's.
// Hops follow the edges' direction (op.backward lists each node's targets).
LocalRows local_rows(const torch::Tensor& seed, const MeanOperator& op, int layers);

// Seeds of node features [B, C, H, W] at the graph's nodes: any channel from
// kNumStaticNodeChannels on non-zero. Returns false (and leaves `seed`
// undefined) when some scene's floor channels differ from scene 0's, which
// the local path cannot serve.
bool local_seeds(const torch::Tensor& node, const torch::Tensor& cell_of_node, int static_channels,
                 torch::Tensor& seed);

// Layer `level`'s [h, m] for rows [0, level_end[level]): h^{level-1} and its
// neighbour mean, read from `local` [level_end[level - 1], F] (the previous
// layer's local rows) where the node is within level - 1 hops of a seed and
// from `floor` [V, F] (the previous layer on the empty floor) elsewhere.
// Gradients flow to both.
torch::Tensor local_self_and_mean(const torch::Tensor& local, const torch::Tensor& floor,
                                  const LocalRows& rows, const MeanOperator& op, int level);

// Every scene's readout over all V nodes of the final embeddings, mean (+)
// max [B, 2F], with `local` [rows, F] where a row exists and `floor` [V, F]
// elsewhere. Gradients flow to both.
torch::Tensor local_readout(const torch::Tensor& local, const torch::Tensor& floor,
                            const LocalRows& rows);

}  // namespace gp::model_detail
