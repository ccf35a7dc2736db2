// The graph operators of the GraphProx GNN (graphprox_net.h), written by hand
// for speed on CPU: neighbour sums on the grid, the neighbour mean as a
// sparse matrix with its own autograd, the actor's window gather and the
// node rows of the graph's free cells. Internal to common/model.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

// A kernel compiled twice, AVX2 and baseline x86-64, picked at load time;
// without FMA both give the same bits. Clang 14 (the fuzz build) cannot
// multiversion a template: baseline only.
#if defined(__clang__)
#define GRAPHPROX_AVX2_CLONES
#else
#define GRAPHPROX_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif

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

// Where the final embedding of grid cell `cell` of scene `scene` lives in the
// tables [a; b] of gather_windows: -1 for an obstacle (node_of_cell -1);
// without local rows, row scene * scene_stride + node of table a; with them
// (the local path), local row local_row_of[scene * nodes + node] of a, or
// floor row node of b where that is -1.
struct CellRows {
  std::vector<int64_t> node_of_cell;  // [H * W]
  int64_t scene_stride = 0;
  const int64_t* local_row_of = nullptr;
  int64_t nodes = 0, local_rows = 0;
  int64_t row(int64_t scene, int64_t cell) const {
    const int64_t node = node_of_cell[static_cast<size_t>(cell)];
    if (node < 0) return -1;
    if (local_row_of == nullptr) return scene * scene_stride + node;
    const int64_t local = local_row_of[scene * nodes + node];
    return local >= 0 ? local : local_rows + node;
  }
};

// The actor's input: out[s, n] = t[index[s, n, 0]] (+) ... (+)
// t[index[s, n, S - 1]] (+) extra[s, n], with t = [a; b] the rows of table a
// [A, F] then those of table b [Bt, F] (which may have none), and 0 for index
// -1; index int64 [Sc, N, S], extra [Sc, N, X] (no gradient) ->
// [Sc, N, S * F + X]. Gradients flow to both tables.
torch::Tensor gather_windows(const torch::Tensor& a, const torch::Tensor& b,
                             const torch::Tensor& index, const torch::Tensor& extra);

// Rows [B * V, C] of the node features of the graph's nodes, node[b, :, cell_of_node[v]].
torch::Tensor node_rows(const torch::Tensor& node, const torch::Tensor& cell_of_node);

}  // namespace gp::model_detail
