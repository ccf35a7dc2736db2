#include "model/local_rows.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <vector>

namespace gp::model_detail {

LocalRows local_rows(const torch::Tensor& seed, const MeanOperator& op, int layers) {
  TORCH_CHECK(seed.dim() == 2 && seed.scalar_type() == torch::kUInt8, "seed must be uint8 [B, V]");
  const torch::Tensor s = seed.contiguous();
  const int64_t b = s.size(0), v = s.size(1);
  const int64_t* out_ptr = op.backward.ptr.data_ptr<int64_t>();
  const int64_t* out_col = op.backward.col.data_ptr<int64_t>();
  const uint8_t* sp = s.data_ptr<uint8_t>();
  LocalRows r;
  r.batch = b;
  r.nodes = v;
  // Hop distance per (scene, node) by a breadth-first search from the seeds,
  // cut at `layers`; -1 beyond.
  std::vector<int32_t> hops(static_cast<size_t>(b * v), -1);
  std::vector<int64_t> count(static_cast<size_t>(layers) + 1, 0);
  std::vector<int32_t> frontier, next;
  for (int64_t bb = 0; bb < b; ++bb) {
    int32_t* d = hops.data() + bb * v;
    frontier.clear();
    for (int64_t i = 0; i < v; ++i)
      if (sp[bb * v + i]) {
        d[i] = 0;
        frontier.push_back(static_cast<int32_t>(i));
      }
    for (int level = 0; !frontier.empty(); ++level) {
      count[static_cast<size_t>(level)] += static_cast<int64_t>(frontier.size());
      if (level == layers) break;
      next.clear();
      for (const int32_t j : frontier)
        for (int64_t e = out_ptr[j]; e < out_ptr[j + 1]; ++e) {
          const int64_t i = out_col[e];
          if (d[i] < 0) {
            d[i] = level + 1;
            next.push_back(static_cast<int32_t>(i));
          }
        }
      frontier.swap(next);
    }
  }
  r.level_end.assign(static_cast<size_t>(layers) + 1, 0);
  std::vector<int64_t> at(static_cast<size_t>(layers) + 1, 0);
  for (int k = 0; k <= layers; ++k) {
    r.level_end[static_cast<size_t>(k)] = (k > 0 ? r.level_end[k - 1] : 0) + count[k];
    at[static_cast<size_t>(k)] = k > 0 ? r.level_end[k - 1] : 0;
  }
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  r.scene = torch::empty({r.rows()}, i64);
  r.node = torch::empty({r.rows()}, i64);
  r.row_of = torch::empty({b, v}, i64);
  int64_t* scene = r.scene.data_ptr<int64_t>();
  int64_t* node = r.node.data_ptr<int64_t>();
  int64_t* row_of = r.row_of.data_ptr<int64_t>();
  for (int64_t bb = 0; bb < b; ++bb)
    for (int64_t i = 0; i < v; ++i) {
      const int32_t d = hops[static_cast<size_t>(bb * v + i)];
      if (d < 0) {
        row_of[bb * v + i] = -1;
        continue;
      }
      const int64_t row = at[static_cast<size_t>(d)]++;
      scene[row] = bb;
      node[row] = i;
      row_of[bb * v + i] = row;
    }
  return r;
}

bool local_seeds(const torch::Tensor& node, const torch::Tensor& cell_of_node, int static_channels,
                 torch::Tensor& seed) {
  const torch::Tensor x = node.contiguous();
  const int64_t b = x.size(0), c = x.size(1), cells = x.size(2) * x.size(3);
  const int64_t v = cell_of_node.size(0);
  const int64_t* cell = cell_of_node.data_ptr<int64_t>();
  const float* xp = x.data_ptr<float>();
  for (int64_t bb = 1; bb < b; ++bb)
    for (int64_t k = 0; k < std::min<int64_t>(static_channels, c); ++k) {
      const float* a = xp + k * cells;
      const float* o = xp + (bb * c + k) * cells;
      for (int64_t i = 0; i < v; ++i)
        if (a[cell[i]] != o[cell[i]]) return false;
    }
  seed = torch::zeros({b, v}, torch::TensorOptions().dtype(torch::kUInt8));
  uint8_t* sp = seed.data_ptr<uint8_t>();
  for (int64_t bb = 0; bb < b; ++bb)
    for (int64_t k = static_channels; k < c; ++k) {
      const float* plane = xp + (bb * c + k) * cells;
      for (int64_t i = 0; i < v; ++i)
        if (plane[cell[i]] != 0.0f) sp[bb * v + i] = 1;
    }
  return true;
}

namespace {

// Rows and their sources, as raw pointers, for the kernels below. A source of
// layer `level` is (b, j) -> the local row of j in scene b when j is within
// level - 1 hops of a seed, else floor row j.
struct Sources {
  const int64_t* scene;
  const int64_t* node;
  const int64_t* row_of;
  int64_t v, local_rows;  // rows of the previous layer's local table
  // Local row of (b, j), or -1 for the floor's row.
  int64_t local(int64_t b, int64_t j) const {
    const int64_t row = row_of[b * v + j];
    return row >= 0 && row < local_rows ? row : -1;
  }
};

// The graph and tables of one layer's kernels; f the row width.
struct Kernel {
  Sources src;
  const int64_t* ptr;
  const int64_t* col;
  const float* w;
  const float* local;
  const float* floor;
  int64_t f;
};

// out[k] += w * in[k] for k < f, with f fixed at compile time when F > 0.
template <int F>
inline void axpy(float* __restrict out, const float* __restrict in, float w, int64_t f) {
  const int64_t n = F > 0 ? F : f;
  for (int64_t k = 0; k < n; ++k) out[k] += w * in[k];
}

// Rows [begin, end) of [h, m] (LocalSelfAndMean's forward) into y [rows, 2f].
template <int F>
GRAPHPROX_AVX2_CLONES void forward_rows(const Kernel& k, int64_t begin, int64_t end, float* y) {
  const int64_t f = F > 0 ? F : k.f;
  for (int64_t r = begin; r < end; ++r) {
    const int64_t b = k.src.scene[r], i = k.src.node[r];
    float* out = y + r * 2 * f;
    const float* self = r < k.src.local_rows ? k.local + r * f : k.floor + i * f;
    std::copy(self, self + f, out);
    float* m = out + f;
    std::fill(m, m + f, 0.0f);
    for (int64_t e = k.ptr[i]; e < k.ptr[i + 1]; ++e) {
      const int64_t l = k.src.local(b, k.col[e]);
      axpy<F>(m, l >= 0 ? k.local + l * f : k.floor + k.col[e] * f, k.w[e], f);
    }
  }
}

// LocalSelfAndMean's backward: g [rows, 2f] into d_local and d_floor.
template <int F>
GRAPHPROX_AVX2_CLONES void backward_rows(const Kernel& k, int64_t rows, const float* g,
                                         float* d_local, float* d_floor) {
  const int64_t f = F > 0 ? F : k.f;
  for (int64_t r = 0; r < rows; ++r) {
    const int64_t b = k.src.scene[r], i = k.src.node[r];
    const float* gs = g + r * 2 * f;
    axpy<F>(r < k.src.local_rows ? d_local + r * f : d_floor + i * f, gs, 1.0f, f);
    for (int64_t e = k.ptr[i]; e < k.ptr[i + 1]; ++e) {
      const int64_t l = k.src.local(b, k.col[e]);
      axpy<F>(l >= 0 ? d_local + l * f : d_floor + k.col[e] * f, gs + f, k.w[e], f);
    }
  }
}

class LocalSelfAndMean : public torch::autograd::Function<LocalSelfAndMean> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& local,
                               const torch::Tensor& floor, const LocalRows& rows,
                               const MeanOperator& op, int64_t level) {
    const torch::Tensor lo = local.contiguous(), fl = floor.contiguous();
    const int64_t f = fl.size(1);
    const int64_t out_rows = rows.level_end[static_cast<size_t>(level)];
    const int64_t in_rows = rows.level_end[static_cast<size_t>(level - 1)];
    TORCH_CHECK(lo.size(0) == in_rows && lo.size(1) == f, "local rows must be [", in_rows, ", ", f,
                "]");
    torch::Tensor y = torch::empty({out_rows, 2 * f}, fl.options());
    const Sources src{rows.scene.data_ptr<int64_t>(), rows.node.data_ptr<int64_t>(),
                      rows.row_of.data_ptr<int64_t>(), rows.nodes, in_rows};
    const int64_t* ptr = op.forward.ptr.data_ptr<int64_t>();
    const int64_t* col = op.forward.col.data_ptr<int64_t>();
    const float* w = op.forward.weight.data_ptr<float>();
    const float* lp = lo.data_ptr<float>();
    const float* fp = fl.data_ptr<float>();
    float* yp = y.data_ptr<float>();
    const Kernel k{src, ptr, col, w, lp, fp, f};
    at::parallel_for(0, out_rows, 256, [&](int64_t begin, int64_t end) {
      if (f == 32) {
        forward_rows<32>(k, begin, end, yp);
      } else {
        forward_rows<0>(k, begin, end, yp);
      }
    });
    ctx->saved_data["scene"] = rows.scene;
    ctx->saved_data["node"] = rows.node;
    ctx->saved_data["row_of"] = rows.row_of;
    ctx->saved_data["ptr"] = op.forward.ptr;
    ctx->saved_data["col"] = op.forward.col;
    ctx->saved_data["weight"] = op.forward.weight;
    ctx->saved_data["in_rows"] = in_rows;
    ctx->saved_data["floor_rows"] = fl.size(0);
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor g = grads[0].contiguous();
    const int64_t in_rows = ctx->saved_data["in_rows"].toInt();
    const torch::Tensor row_of = ctx->saved_data["row_of"].toTensor();
    const Sources src{ctx->saved_data["scene"].toTensor().data_ptr<int64_t>(),
                      ctx->saved_data["node"].toTensor().data_ptr<int64_t>(),
                      row_of.data_ptr<int64_t>(), row_of.size(1), in_rows};
    const torch::Tensor ptr_t = ctx->saved_data["ptr"].toTensor();
    const torch::Tensor col_t = ctx->saved_data["col"].toTensor();
    const torch::Tensor w_t = ctx->saved_data["weight"].toTensor();
    const int64_t* ptr = ptr_t.data_ptr<int64_t>();
    const int64_t* col = col_t.data_ptr<int64_t>();
    const float* w = w_t.data_ptr<float>();
    const int64_t out_rows = g.size(0), f = g.size(1) / 2;
    torch::Tensor d_local = torch::zeros({in_rows, f}, g.options());
    torch::Tensor d_floor = torch::zeros({ctx->saved_data["floor_rows"].toInt(), f}, g.options());
    float* dl = d_local.data_ptr<float>();
    float* df = d_floor.data_ptr<float>();
    const float* gp = g.data_ptr<float>();
    // A scatter: many rows feed one floor row, so this runs on one thread.
    const Kernel k{src, ptr, col, w, nullptr, nullptr, f};
    if (f == 32) {
      backward_rows<32>(k, out_rows, gp, dl, df);
    } else {
      backward_rows<0>(k, out_rows, gp, dl, df);
    }
    return {d_local, d_floor, torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

class LocalReadout : public torch::autograd::Function<LocalReadout> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& local,
                               const torch::Tensor& floor, const LocalRows& rows) {
    const torch::Tensor lo = local.contiguous(), fl = floor.contiguous();
    const int64_t b = rows.batch, v = rows.nodes, f = fl.size(1), p = rows.rows();
    TORCH_CHECK(lo.size(0) == p && fl.size(0) == v, "local_readout: shapes disagree");
    torch::Tensor y = torch::empty({b, 2 * f}, fl.options());
    // Source of each maximum: local row r, or p + floor row i.
    torch::Tensor arg = torch::empty({b, f}, rows.row_of.options());
    const int64_t* row_of = rows.row_of.data_ptr<int64_t>();
    const float* lp = lo.data_ptr<float>();
    const float* fp = fl.data_ptr<float>();
    float* yp = y.data_ptr<float>();
    int64_t* ap = arg.data_ptr<int64_t>();
    at::parallel_for(0, b, 1, [&](int64_t begin, int64_t end) {
      std::vector<double> sum(static_cast<size_t>(f));
      for (int64_t bb = begin; bb < end; ++bb) {
        float* mean = yp + bb * 2 * f;
        float* max = mean + f;
        int64_t* am = ap + bb * f;
        std::fill(sum.begin(), sum.end(), 0.0);
        for (int64_t i = 0; i < v; ++i) {
          const int64_t row = row_of[bb * v + i];
          const int64_t source = row >= 0 ? row : p + i;
          const float* x = row >= 0 ? lp + row * f : fp + i * f;
          for (int64_t c = 0; c < f; ++c) {
            sum[static_cast<size_t>(c)] += x[c];
            if (i == 0 || x[c] > max[c]) {
              max[c] = x[c];
              am[c] = source;
            }
          }
        }
        for (int64_t c = 0; c < f; ++c)
          mean[c] = static_cast<float>(sum[static_cast<size_t>(c)] / static_cast<double>(v));
      }
    });
    ctx->saved_data["row_of"] = rows.row_of;
    ctx->saved_data["arg"] = arg;
    ctx->saved_data["rows"] = p;
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor g = grads[0].contiguous();
    const torch::Tensor row_of_t = ctx->saved_data["row_of"].toTensor();
    const torch::Tensor arg_t = ctx->saved_data["arg"].toTensor();
    const int64_t p = ctx->saved_data["rows"].toInt();
    const int64_t b = row_of_t.size(0), v = row_of_t.size(1), f = g.size(1) / 2;
    torch::Tensor d_local = torch::zeros({p, f}, g.options());
    torch::Tensor d_floor = torch::zeros({v, f}, g.options());
    const int64_t* row_of = row_of_t.data_ptr<int64_t>();
    const int64_t* arg = arg_t.data_ptr<int64_t>();
    const float* gp = g.data_ptr<float>();
    float* dl = d_local.data_ptr<float>();
    float* df = d_floor.data_ptr<float>();
    std::vector<float> gm(static_cast<size_t>(f));
    for (int64_t bb = 0; bb < b; ++bb) {
      for (int64_t c = 0; c < f; ++c)
        gm[static_cast<size_t>(c)] = gp[bb * 2 * f + c] / static_cast<float>(v);
      for (int64_t i = 0; i < v; ++i) {
        const int64_t row = row_of[bb * v + i];
        float* d = row >= 0 ? dl + row * f : df + i * f;
        for (int64_t c = 0; c < f; ++c) d[c] += gm[static_cast<size_t>(c)];
      }
      for (int64_t c = 0; c < f; ++c) {
        const int64_t source = arg[bb * f + c];
        float* d = source < p ? dl + source * f : df + (source - p) * f;
        d[c] += gp[bb * 2 * f + f + c];
      }
    }
    return {d_local, d_floor, torch::Tensor()};
  }
};

}  // namespace

torch::Tensor local_self_and_mean(const torch::Tensor& local, const torch::Tensor& floor,
                                  const LocalRows& rows, const MeanOperator& op, int level) {
  TORCH_CHECK(level >= 1 && level < static_cast<int>(rows.level_end.size()),
              "local_self_and_mean: level ", level, " out of range");
  return LocalSelfAndMean::apply(local, floor, rows, op, static_cast<int64_t>(level));
}

torch::Tensor local_readout(const torch::Tensor& local, const torch::Tensor& floor,
                            const LocalRows& rows) {
  return LocalReadout::apply(local, floor, rows);
}

}  // namespace gp::model_detail
