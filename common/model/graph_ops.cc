#include "model/graph_ops.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <vector>

namespace gp::model_detail {

namespace tf = torch::nn::functional;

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

MeanOperator mean_operator(const torch::Tensor& edge_index, int64_t v) {
  TORCH_CHECK(
      edge_index.dim() == 2 && edge_index.size(0) == 2 && edge_index.scalar_type() == torch::kInt64,
      "edge_index must be int64 [2, E]");
  const torch::Tensor e = edge_index.contiguous();
  const int64_t n = e.size(1);
  const int64_t* src = e.data_ptr<int64_t>();
  const int64_t* dst = src + n;
  std::vector<int64_t> in_degree(static_cast<size_t>(v), 0), out_degree(static_cast<size_t>(v), 0);
  for (int64_t k = 0; k < n; ++k) {
    TORCH_CHECK(src[k] >= 0 && src[k] < v && dst[k] >= 0 && dst[k] < v, "edge ", k, " (", src[k],
                " -> ", dst[k], ") is not between nodes of [0, ", v, ")");
    ++in_degree[static_cast<size_t>(dst[k])];
    ++out_degree[static_cast<size_t>(src[k])];
  }
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  const auto fill = [&](const std::vector<int64_t>& degree, const int64_t* row,
                        const int64_t* col) {
    Csr csr{torch::empty({v + 1}, i64), torch::empty({n}, i64),
            torch::empty({n}, torch::TensorOptions().dtype(torch::kFloat32))};
    int64_t* ptr = csr.ptr.data_ptr<int64_t>();
    int64_t* cp = csr.col.data_ptr<int64_t>();
    float* wp = csr.weight.data_ptr<float>();
    ptr[0] = 0;
    for (int64_t i = 0; i < v; ++i) ptr[i + 1] = ptr[i] + degree[static_cast<size_t>(i)];
    std::vector<int64_t> next(ptr, ptr + v);
    for (int64_t k = 0; k < n; ++k) {
      const int64_t at = next[static_cast<size_t>(row[k])]++;
      cp[at] = col[k];
      wp[at] = 1.0f / static_cast<float>(in_degree[static_cast<size_t>(dst[k])]);
    }
    return csr;
  };
  return MeanOperator{fill(in_degree, dst, src), fill(out_degree, src, dst)};
}

namespace {

// Rows [begin, end) of spmm below with the row width fixed at compile time
// (F > 0, a multiple of 8) or not (F = 0), so that the accumulator stays in
// vector registers (GCC's auto-vectoriser spilled it to the stack: 3x slower). Compiled twice (AVX2
// and baseline x86-64, picked at load time); without FMA both give the same bits.
template <int F>
GRAPHPROX_AVX2_CLONES void spmm_rows(const int64_t* __restrict ptr, const int64_t* __restrict col,
                                     const float* __restrict w, int64_t begin, int64_t end,
                                     int64_t v, int64_t f_runtime, const float* __restrict x,
                                     int64_t ldx, float* __restrict y, int64_t ldy,
                                     const float* __restrict add, int64_t ldadd) {
  constexpr int64_t kMax = F > 0 ? F : 1;
  const int64_t f = F > 0 ? F : f_runtime;
  for (int64_t r = begin; r < end; ++r) {
    const int64_t i = r % v;
    const float* __restrict xb = x + (r - i) * ldx;
    float* __restrict out = y + r * ldy;
    if (F > 0) {
      // Four 8-float vectors (GCC vector extension; unaligned, may alias floats).
      using V8 = float __attribute__((vector_size(32), aligned(4), may_alias));
      constexpr int kVectors = kMax >= 8 ? static_cast<int>(kMax) / 8 : 1;
      V8 acc[kVectors];
      for (int q = 0; q < kVectors; ++q)
        acc[q] = add ? reinterpret_cast<const V8*>(add + r * ldadd)[q] : V8{};
      for (int64_t e = ptr[i]; e < ptr[i + 1]; ++e) {
        const float we = w[e];
        const V8* s = reinterpret_cast<const V8*>(xb + col[e] * ldx);
        for (int q = 0; q < kVectors; ++q) acc[q] += we * s[q];
      }
      for (int q = 0; q < kVectors; ++q) reinterpret_cast<V8*>(out)[q] = acc[q];
    } else {
      for (int64_t k = 0; k < f; ++k) out[k] = add ? add[r * ldadd + k] : 0.0f;
      for (int64_t e = ptr[i]; e < ptr[i + 1]; ++e) {
        const float we = w[e];
        const float* __restrict s = xb + col[e] * ldx;
        for (int64_t k = 0; k < f; ++k) out[k] += we * s[k];
      }
    }
  }
}

// y[b, i, 0:f] = sum_e w_e x[b, col_e, 0:f] (+ add[b, i, 0:f] when given), for
// b < batch, i < v; ld* are the row strides in floats. y must not overlap x.
void spmm(const Csr& a, int64_t batch, int64_t v, int64_t f, const float* x, int64_t ldx, float* y,
          int64_t ldy, const float* add, int64_t ldadd) {
  const int64_t* ptr = a.ptr.data_ptr<int64_t>();
  const int64_t* col = a.col.data_ptr<int64_t>();
  const float* w = a.weight.data_ptr<float>();
  at::parallel_for(0, batch * v, 256, [&](int64_t begin, int64_t end) {
    if (f == 32) {
      spmm_rows<32>(ptr, col, w, begin, end, v, f, x, ldx, y, ldy, add, ldadd);
    } else {
      spmm_rows<0>(ptr, col, w, begin, end, v, f, x, ldx, y, ldy, add, ldadd);
    }
  });
}

// [h, m] for x = h [B * V, F]: [B * V, 2F] with m the neighbour mean, ready
// for one matmul with [W_self, W_nbr]. Backward: dh = dy[:, :F] + M^T dy[:, F:].
class SelfAndMean : public torch::autograd::Function<SelfAndMean> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const MeanOperator& op, int64_t v) {
    const torch::Tensor h = x.contiguous();
    const int64_t f = h.size(1), batch = h.size(0) / v;
    torch::Tensor y = torch::empty({h.size(0), 2 * f}, h.options());
    y.narrow(1, 0, f).copy_(h);
    spmm(op.forward, batch, v, f, h.data_ptr<float>(), f, y.data_ptr<float>() + f, 2 * f, nullptr,
         0);
    ctx->saved_data["ptr"] = op.backward.ptr;
    ctx->saved_data["col"] = op.backward.col;
    ctx->saved_data["weight"] = op.backward.weight;
    ctx->saved_data["v"] = v;
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const Csr back{ctx->saved_data["ptr"].toTensor(), ctx->saved_data["col"].toTensor(),
                   ctx->saved_data["weight"].toTensor()};
    const int64_t v = ctx->saved_data["v"].toInt();
    const torch::Tensor g = grads[0].contiguous();
    const int64_t f = g.size(1) / 2, batch = g.size(0) / v;
    torch::Tensor dx = torch::empty({g.size(0), f}, g.options());
    spmm(back, batch, v, f, g.data_ptr<float>() + f, 2 * f, dx.data_ptr<float>(), f,
         g.data_ptr<float>(), 2 * f);
    return {dx, torch::Tensor(), torch::Tensor()};
  }
};

// The actor's input from the rows of [a; b] (see graph_ops.h).
class GatherWindows : public torch::autograd::Function<GatherWindows> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& a,
                               const torch::Tensor& b, const torch::Tensor& index,
                               const torch::Tensor& extra) {
    const torch::Tensor ta = a.contiguous(), tb = b.contiguous(), e = extra.contiguous();
    const int64_t f = ta.size(1), a_rows = ta.size(0), b_rows = tb.size(0);
    TORCH_CHECK(tb.size(1) == f, "gather_windows: tables of different widths");
    const int64_t scenes = index.size(0), n = index.size(1), s = index.size(2);
    const int64_t ex = e.size(2), width = s * f + ex;
    torch::Tensor y = torch::empty({scenes, n, width}, ta.options());
    const float* ap = ta.data_ptr<float>();
    const float* bp = tb.data_ptr<float>();
    const float* ep = e.data_ptr<float>();
    const int64_t* ip = index.data_ptr<int64_t>();
    float* yp = y.data_ptr<float>();
    for (int64_t k = 0; k < scenes * n * s; ++k)
      TORCH_CHECK(ip[k] >= -1 && ip[k] < a_rows + b_rows, "gather_windows: index ", ip[k],
                  " outside the ", a_rows + b_rows, " rows");
    at::parallel_for(0, scenes * n, 16, [&](int64_t begin, int64_t end) {
      for (int64_t r = begin; r < end; ++r) {
        float* out = yp + r * width;
        for (int64_t k = 0; k < s; ++k, out += f) {
          const int64_t row = ip[r * s + k];
          if (row < 0) {
            std::fill(out, out + f, 0.0f);
          } else {
            const float* src = row < a_rows ? ap + row * f : bp + (row - a_rows) * f;
            std::copy(src, src + f, out);
          }
        }
        std::copy(ep + r * ex, ep + (r + 1) * ex, out);
      }
    });
    ctx->saved_data["index"] = index;
    ctx->saved_data["a_rows"] = a_rows;
    ctx->saved_data["b_rows"] = b_rows;
    ctx->saved_data["f"] = f;
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor index = ctx->saved_data["index"].toTensor();
    const int64_t a_rows = ctx->saved_data["a_rows"].toInt();
    const int64_t f = ctx->saved_data["f"].toInt();
    const torch::Tensor g = grads[0].contiguous();
    const int64_t rows = index.size(0) * index.size(1), s = index.size(2), width = g.size(2);
    torch::Tensor da = torch::zeros({a_rows, f}, g.options());
    torch::Tensor db = torch::zeros({ctx->saved_data["b_rows"].toInt(), f}, g.options());
    const float* gp = g.data_ptr<float>();
    const int64_t* ip = index.data_ptr<int64_t>();
    float* dap = da.data_ptr<float>();
    float* dbp = db.data_ptr<float>();
    // A scatter (windows overlap): one thread.
    for (int64_t r = 0; r < rows; ++r) {
      const float* in = gp + r * width;
      for (int64_t k = 0; k < s; ++k, in += f) {
        const int64_t row = ip[r * s + k];
        if (row < 0) continue;
        float* out = row < a_rows ? dap + row * f : dbp + (row - a_rows) * f;
        for (int64_t c = 0; c < f; ++c) out[c] += in[c];
      }
    }
    return {da, db, torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor self_and_mean(const torch::Tensor& x, const MeanOperator& op, int64_t v) {
  return SelfAndMean::apply(x, op, v);
}

torch::Tensor gather_windows(const torch::Tensor& a, const torch::Tensor& b,
                             const torch::Tensor& index, const torch::Tensor& extra) {
  return GatherWindows::apply(a, b, index, extra);
}

// Rows [B * V, C] of the node features of the graph's nodes, node[b, :, cell_of_node[v]].
torch::Tensor node_rows(const torch::Tensor& node, const torch::Tensor& cell_of_node) {
  const torch::Tensor x = node.contiguous();
  const int64_t b = x.size(0), c = x.size(1), cells = x.size(2) * x.size(3);
  const int64_t v = cell_of_node.size(0);
  const int64_t* cell = cell_of_node.data_ptr<int64_t>();
  for (int64_t i = 0; i < v; ++i)
    TORCH_CHECK(cell[i] >= 0 && cell[i] < cells, "cell_of_node[", i, "] = ", cell[i],
                " is outside the grid");
  torch::Tensor y = torch::empty({b * v, c}, x.options());
  const float* xp = x.data_ptr<float>();
  float* yp = y.data_ptr<float>();
  for (int64_t bb = 0; bb < b; ++bb)
    for (int64_t i = 0; i < v; ++i)
      for (int64_t k = 0; k < c; ++k) yp[(bb * v + i) * c + k] = xp[(bb * c + k) * cells + cell[i]];
  return y;
}
}  // namespace gp::model_detail
