// The graph operators of the GraphProx GNN (graphprox_net.h), written by hand
// for speed on CPU: neighbour sums on the grid, the neighbour mean as a
// sparse matrix with its own autograd, the actor's window gather and the
// node rows of the graph's free cells. Internal to common/model.
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace gp::model_detail {

// Sum of the 4-neighbours (N, E, S, W) of every cell of a [H, W] plane, zero
// outside the grid.
torch::Tensor neighbour_sum_plane(const torch::Tensor& x);

// The same for every channel of x [B, H, W, F].
torch::Tensor neighbour_sum_grid(const torch::Tensor& x);

// A sparse matrix in compressed rows: row i holds weight[e] at column col[e]
// for e in [ptr[i], ptr[i + 1]); int64 ptr [V + 1], int64 col [E], float weight [E].
struct Csr {
  torch::Tensor ptr, col, weight;
};

// The neighbour mean of the graph given by edge_index (row 0 sources, row 1
// targets) as a [V, V] matrix, m_i = sum_{e: j -> i} h_j / deg_i with deg_i
// the number of edges into i (at least 1), and its transpose, which the
// backward pass multiplies by. Edges keep their order within a row.
struct MeanOperator {
  Csr forward, backward;
};

MeanOperator mean_operator(const torch::Tensor& edge_index, int64_t v);

// [h, m] for x = h [B * V, F]: [B * V, 2F] with m the neighbour mean, ready
// for one matmul with [W_self, W_nbr]. Backward: dh = dy[:, :F] + M^T dy[:, F:].
torch::Tensor self_and_mean(const torch::Tensor& x, const MeanOperator& op, int64_t v);

// The actor's input: out[b, n] = x[b, index[b, n, 0]] (+) ... (+)
// x[b, index[b, n, S - 1]] (+) extra[b, n], with 0 for index -1; x [B, R, F],
// index int64 [B, N, S], extra [B, N, X] (no gradient) -> [B, N, S * F + X].
torch::Tensor gather_windows(const torch::Tensor& x, const torch::Tensor& index,
                             const torch::Tensor& extra);

// Rows [B * V, C] of the node features of the graph's nodes, node[b, :, cell_of_node[v]].
torch::Tensor node_rows(const torch::Tensor& node, const torch::Tensor& cell_of_node);

}  // namespace gp::model_detail
