#include "model/graphprox_net.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "model/graph_ops.h"
#include "model/intent_windows.h"
#include "model/layers.h"

namespace gp {
namespace {

using model_detail::gather_windows;
using model_detail::local_readout;
using model_detail::local_rows;
using model_detail::local_seeds;
using model_detail::local_self_and_mean;
using model_detail::make_linear;
using model_detail::make_mlp;
using model_detail::mean_operator;
using model_detail::MeanOperator;
using model_detail::neighbour_sum_grid;
using model_detail::neighbour_sum_plane;
using model_detail::node_rows;
using model_detail::self_and_mean;

// The node of each grid cell, -1 for obstacles.
std::vector<int64_t> node_of_cells(const torch::Tensor& cell_of_node, int64_t cells) {
  std::vector<int64_t> row_of_cell(static_cast<size_t>(cells), -1);
  const int64_t* cell = cell_of_node.data_ptr<int64_t>();
  for (int64_t i = 0; i < cell_of_node.size(0); ++i) row_of_cell[static_cast<size_t>(cell[i])] = i;
  return row_of_cell;
}

// `blocked` ([count, 5] bool, the illegal moves of robots `rows`) with the
// moves reserved by the robots above them added (ModelInputs::reserve); a
// robot left with no move may only wait.
torch::Tensor with_reservations(const torch::Tensor& blocked, const int64_t* cell,
                                const torch::Tensor& robot, const int64_t* committed, int64_t h,
                                int64_t w, const int64_t* rows, int64_t count,
                                model_detail::IntentScratch& scratch) {
  torch::Tensor reserved = torch::empty({count, kNumActions}, torch::kUInt8);
  model_detail::reserved_moves(cell, robot.data_ptr<float>(), committed, robot.size(0),
                               robot.size(1), robot.size(2), h, w, rows, count,
                               reserved.data_ptr<uint8_t>(), scratch);
  const torch::Tensor with = blocked.logical_or(reserved.to(torch::kBool));
  torch::Tensor wait_only = torch::ones_like(with);
  wait_only.select(1, 0).fill_(false);
  return torch::where(with.all(1, true), wait_only, with);
}

}  // namespace

ModelInputs wrap_inputs(const FeatureBatch& batch, const MapTensors& map) {
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  ModelInputs in;
  in.node = torch::from_blob(const_cast<float*>(batch.node.data()), batch.node_shape(), f32);
  in.robot = torch::from_blob(const_cast<float*>(batch.robot.data()), batch.robot_shape(), f32);
  in.robot_cell = torch::from_blob(const_cast<int64_t*>(batch.robot_cell.data()),
                                   batch.robot_index_shape(), i64);
  in.robot_node = torch::from_blob(const_cast<int64_t*>(batch.robot_node.data()),
                                   batch.robot_index_shape(), i64);
  in.action_mask =
      torch::from_blob(const_cast<uint8_t*>(batch.action_mask.data()), batch.mask_shape(),
                       torch::TensorOptions().dtype(torch::kUInt8));
  in.free_mask =
      torch::from_blob(const_cast<float*>(map.free_mask.data()), {map.height, map.width}, f32);
  in.cell_of_node =
      torch::from_blob(const_cast<int64_t*>(map.cell_of_node.data()), {map.num_nodes}, i64);
  in.edge_index =
      torch::from_blob(const_cast<int64_t*>(map.edge_index.data()), {2, map.num_edges}, i64);
  return in;
}

GraphProxNetImpl::GraphProxNetImpl(const GraphProxConfig& config) : config_(config) {
  validate(config_);
  const int64_t f = config_.width;
  const double g = std::sqrt(2.0);
  encoder_ = register_module("encoder", make_linear(config_.node_channels, f, g));
  for (int k = 0; k < config_.layers; ++k) {
    const std::string name = "layer" + std::to_string(k);
    if (config_.update == MessageUpdate::kLinear) {
      self_.push_back(register_module(name + "_self", make_linear(f, f, g)));
      nbr_.push_back(register_module(name + "_nbr", make_linear(f, f, g, /*bias=*/false)));
    } else {
      torch::nn::GRUCell gru(torch::nn::GRUCellOptions(f, f));
      torch::NoGradGuard no_grad;
      torch::nn::init::orthogonal_(gru->weight_ih, 1.0);
      torch::nn::init::orthogonal_(gru->weight_hh, 1.0);
      gru->bias_ih.zero_();
      gru->bias_hh.zero_();
      gru_.push_back(register_module(name + "_gru", gru));
    }
  }
  const int64_t side = 2 * config_.actor_radius + 1;
  actor_ = register_module("actor", make_mlp(side * side * f + config_.robot_features,
                                             config_.hidden, kNumActions, 0.01));
  if (config_.intent_rounds > 0) {
    intent_ = register_module("intent",
                              make_mlp(2 * side * side + kNumActions + f + config_.robot_features,
                                       config_.hidden, kNumActions, 0.0));
  }
  const int64_t critic_in =
      config_.critic == CriticKind::kPerRobot ? 3 * f + config_.robot_features : 2 * f;
  critic_ = register_module("critic", make_mlp(critic_in, config_.hidden, 1, 1.0));
}

torch::Tensor GraphProxNetImpl::update(int k, const torch::Tensor& hm, const torch::Tensor& h) {
  const auto i = static_cast<size_t>(k);
  const int64_t f = config_.width;
  if (config_.update == MessageUpdate::kLinear) {
    // W_self h + W_nbr m + b as one matmul of [h, m] with [W_self, W_nbr].
    return torch::addmm(self_[i]->bias, hm, torch::cat({self_[i]->weight, nbr_[i]->weight}, 1).t());
  }
  return gru_[i](hm.narrow(1, f, f), h);
}

ModelOutput GraphProxNetImpl::forward(const ModelInputs& in) {
  model_detail::check_inputs(in, config_.node_channels, config_.robot_features);
  const Plan p = plan(in);
  switch (p.path) {
    case MessagePassing::kSparse:
      return forward_sparse(in, p.op);
    case MessagePassing::kLocal:
      return forward_local(in, p);
    default:
      return forward_dense(in);
  }
}

ModelOutput decide(ActorCriticImpl& model, ModelInputs in, const ActionChooser& choose) {
  in.committed = torch::Tensor();
  in.choose = &choose;
  ModelOutput out = model.forward(in);
  if (!out.actions.defined()) out.actions = choose_all(out.logits, choose);
  return out;
}

torch::Tensor choose_all(const torch::Tensor& logits, const ActionChooser& choose) {
  const int64_t scenes = logits.size(0), n = logits.size(1);
  std::vector<int64_t> rows(static_cast<size_t>(scenes * n));
  for (int64_t k = 0; k < scenes * n; ++k) rows[static_cast<size_t>(k)] = k;
  torch::Tensor actions = torch::full({scenes, n}, -1, torch::kInt64);
  choose(logits.reshape({scenes * n, kNumActions}), rows.data(), scenes * n,
         actions.data_ptr<int64_t>());
  return actions;
}

MessagePassing GraphProxNetImpl::choose_message_passing(const ModelInputs& in) const {
  return plan(in).path;
}

GraphProxNetImpl::Plan GraphProxNetImpl::plan(const ModelInputs& in) const {
  Plan p;
  const bool graph = in.edge_index.defined() && in.cell_of_node.defined();
  if (mode_ == MessagePassing::kDense || (mode_ == MessagePassing::kAuto && !graph)) return p;
  TORCH_CHECK(graph, "the sparse and local paths need edge_index and cell_of_node");
  TORCH_CHECK(in.cell_of_node.dim() == 1 && in.cell_of_node.scalar_type() == torch::kInt64,
              "cell_of_node must be int64 [V]");
  const int64_t v = in.cell_of_node.size(0), b = in.node.size(0);
  const int64_t cells = in.node.size(2) * in.node.size(3);
  const torch::Tensor cell_of_node = in.cell_of_node.contiguous();
  for (int64_t i = 0; i < v; ++i) {
    const int64_t cell = cell_of_node.data_ptr<int64_t>()[i];
    TORCH_CHECK(cell >= 0 && cell < cells, "cell_of_node[", i, "] = ", cell,
                " is outside the grid");
  }
  p.op = mean_operator(in.edge_index, v);
  p.path = MessagePassing::kSparse;
  // Measured (graphprox bench model; 40x40, one thread): sparse was faster
  // than dense for B = 1 and for B = 64, on the warehouse and on a map
  // without obstacles. Local computes the floor once (one scene's work) and
  // each scene's rows within reach of its robots and goals: taken when that
  // is clearly less work than every row of every scene. B = 1 never is.
  // Without gradients the floor's embeddings are kept from one pass to the
  // next (floor_levels), so one scene can take the local path too.
  const bool floor_kept = !torch::GradMode::is_enabled();
  if (mode_ == MessagePassing::kSparse || (mode_ == MessagePassing::kAuto && b < 2 && !floor_kept))
    return p;
  torch::Tensor seed;
  const bool floor_shared = local_seeds(in.node, cell_of_node, kNumStaticNodeChannels, seed);
  if (mode_ == MessagePassing::kLocal) {
    TORCH_CHECK(floor_shared, "the local path needs every scene's floor channels (the first ",
                kNumStaticNodeChannels, ") to be scene 0's");
  } else if (!floor_shared) {
    return p;
  }
  p.rows = local_rows(seed, p.op, config_.layers);
  int64_t local_work = floor_kept ? 0 : v * (config_.layers + 1);
  for (const int64_t end : p.rows.level_end) local_work += end;
  const int64_t sparse_work = b * v * (config_.layers + 1);
  // Kept floor: only the local rows count, but each pass pays for the key
  // and the gathers (measured at B = 1, 40x40: faster at 30 robots, slower
  // at 100, where the rows were 63% of sparse's).
  const bool less = floor_kept ? 2 * local_work < sparse_work : 4 * local_work < 3 * sparse_work;
  if (mode_ == MessagePassing::kLocal || less) p.path = MessagePassing::kLocal;
  return p;
}

ModelOutput GraphProxNetImpl::forward_dense(const ModelInputs& in) {
  const int64_t b = in.node.size(0), c = in.node.size(1), h = in.node.size(2), w = in.node.size(3);
  const int64_t f = config_.width;
  TORCH_CHECK(in.free_mask.sizes() == torch::IntArrayRef({h, w}), "free_mask must be [H, W]");
  const torch::Tensor mask4 = in.free_mask.view({1, h, w, 1});
  const torch::Tensor degree = neighbour_sum_plane(in.free_mask).clamp_min(1).view({1, h, w, 1});
  const bool linear = config_.update == MessageUpdate::kLinear;

  // relu(z) * mask as relu(z * mask), in place: the same values and
  // gradients (mask is 0 or 1) without two temporaries.
  torch::Tensor x = encoder_(in.node.permute({0, 2, 3, 1}).reshape({-1, c}))
                        .view({b, h, w, f})
                        .mul_(mask4)
                        .relu_();
  for (int k = 0; k < config_.layers; ++k) {
    const torch::Tensor m = neighbour_sum_grid(x).div_(degree);
    const torch::Tensor hm = torch::cat({x, m}, -1).view({-1, 2 * f});
    const torch::Tensor z = update(k, hm, x.reshape({-1, f})).view({b, h, w, f});
    x = linear ? z.mul_(mask4).relu_() : z * mask4;
  }

  const torch::Tensor mean = x.sum({1, 2}) / in.free_mask.sum();
  const torch::Tensor max =
      x.masked_fill(mask4 == 0, -std::numeric_limits<float>::infinity()).amax({1, 2});
  const torch::Tensor free = in.free_mask.contiguous();
  model_detail::CellRows cells;
  cells.node_of_cell.assign(static_cast<size_t>(h * w), -1);
  for (int64_t cell = 0; cell < h * w; ++cell)
    if (free.data_ptr<float>()[cell] != 0.0f) cells.node_of_cell[static_cast<size_t>(cell)] = cell;
  cells.scene_stride = h * w;
  return heads(in, x.reshape({b * h * w, f}), x.new_empty({0, f}), cells,
               torch::cat({mean, max}, -1));
}

ModelOutput GraphProxNetImpl::forward_sparse(const ModelInputs& in, const MeanOperator& op) {
  const int64_t b = in.node.size(0), h = in.node.size(2), w = in.node.size(3);
  const int64_t f = config_.width;
  const int64_t v = in.cell_of_node.size(0);
  const torch::Tensor cell_of_node = in.cell_of_node.contiguous();
  const bool linear = config_.update == MessageUpdate::kLinear;

  torch::Tensor x = encoder_(node_rows(in.node, cell_of_node)).relu_();  // [B * V, F]
  for (int k = 0; k < config_.layers; ++k) {
    const torch::Tensor z = update(k, self_and_mean(x, op, v), x);
    x = linear ? z.relu_() : z;
  }

  const torch::Tensor x3 = x.view({b, v, f});
  model_detail::CellRows cells;
  cells.node_of_cell = node_of_cells(cell_of_node, h * w);
  cells.scene_stride = v;
  return heads(in, x, x.new_empty({0, f}), cells, torch::cat({x3.mean(1), x3.amax(1)}, -1));
}

ModelOutput GraphProxNetImpl::forward_local(const ModelInputs& in, const Plan& p) {
  const int64_t c = in.node.size(1), h = in.node.size(2), w = in.node.size(3);
  const int64_t f = config_.width;
  const int64_t v = in.cell_of_node.size(0);
  const torch::Tensor cell_of_node = in.cell_of_node.contiguous();
  const bool linear = config_.update == MessageUpdate::kLinear;
  const model_detail::LocalRows& rows = p.rows;

  // Layer 0: the floor's node rows with the robot and goal channels 0, and
  // every seed's own row.
  torch::Tensor floor_in = node_rows(in.node.narrow(0, 0, 1), cell_of_node);
  floor_in.narrow(1, kNumStaticNodeChannels, c - kNumStaticNodeChannels).zero_();
  const int64_t seeds = rows.level_end[0];
  torch::Tensor local_in = torch::empty({seeds, c}, floor_in.options());
  {
    const torch::Tensor node = in.node.contiguous();
    const float* xp = node.data_ptr<float>();
    const int64_t* cell = cell_of_node.data_ptr<int64_t>();
    const int64_t* scene = rows.scene.data_ptr<int64_t>();
    const int64_t* row_node = rows.node.data_ptr<int64_t>();
    float* yp = local_in.data_ptr<float>();
    for (int64_t r = 0; r < seeds; ++r)
      for (int64_t k = 0; k < c; ++k)
        yp[r * c + k] = xp[(scene[r] * c + k) * h * w + cell[row_node[r]]];
  }
  const std::vector<torch::Tensor> floor = floor_levels(floor_in, in.edge_index, p.op);
  torch::Tensor local = encoder_(local_in).relu_();  // [rows of the level, F]
  for (int k = 0; k < config_.layers; ++k) {
    const torch::Tensor hm = local_self_and_mean(local, floor[k], rows, p.op, k + 1);
    const torch::Tensor z_local = update(k, hm, hm.narrow(1, 0, f));
    local = linear ? z_local.relu_() : z_local;
  }

  model_detail::CellRows cells;
  cells.node_of_cell = node_of_cells(cell_of_node, h * w);
  cells.local_row_of = rows.row_of.data_ptr<int64_t>();
  cells.nodes = v;
  cells.local_rows = rows.rows();
  const torch::Tensor& last = floor.back();
  return heads(in, local, last, cells, local_readout(local, last, rows));
}

std::vector<torch::Tensor> GraphProxNetImpl::floor_levels(const torch::Tensor& floor_in,
                                                          const torch::Tensor& edge_index,
                                                          const MeanOperator& op) {
  const auto compute = [&] {
    const int64_t v = floor_in.size(0);
    const bool linear = config_.update == MessageUpdate::kLinear;
    std::vector<torch::Tensor> levels{encoder_(floor_in).relu_()};
    for (int k = 0; k < config_.layers; ++k) {
      const torch::Tensor z = update(k, self_and_mean(levels.back(), op, v), levels.back());
      levels.push_back(linear ? z.relu_() : z);
    }
    return levels;
  };
  // With gradients the levels belong to this pass's graph: nothing to keep.
  if (torch::GradMode::is_enabled()) return compute();
  const uint64_t key = floor_key(floor_in, edge_index);
  std::lock_guard<std::mutex> lock(floor_cache_.mutex);
  auto& kept = floor_cache_.floors;  // most recently used first
  auto it = std::find_if(kept.begin(), kept.end(), [&](const auto& e) { return e.first == key; });
  if (it == kept.end()) {
    kept.emplace_front(key, compute());
    if (kept.size() > FloorLevels::kCapacity) kept.pop_back();
  } else if (it != kept.begin()) {
    kept.splice(kept.begin(), kept, it);
  }
  return kept.front().second;
}

// FNV-1a (by words) over the floor's rows and edges and every parameter's storage and
// version counter (an optimiser step or a load bumps it).
uint64_t GraphProxNetImpl::floor_key(const torch::Tensor& floor_in,
                                     const torch::Tensor& edge_index) const {
  uint64_t hash = 1469598103934665603ull;
  // Eight bytes at a time: a large floor's rows are megabytes.
  const auto mix = [&](const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    size_t i = 0;
    for (; i + 8 <= bytes; i += 8) {
      uint64_t word;
      std::memcpy(&word, p + i, 8);
      hash = (hash ^ word) * 1099511628211ull;
    }
    for (; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  };
  const torch::Tensor rows = floor_in.contiguous(), edges = edge_index.contiguous();
  mix(rows.data_ptr<float>(), static_cast<size_t>(rows.numel()) * sizeof(float));
  mix(edges.data_ptr<int64_t>(), static_cast<size_t>(edges.numel()) * sizeof(int64_t));
  for (const auto& t : parameters()) {
    const void* data = t.data_ptr();
    const uint32_t version = t._version();
    mix(&data, sizeof data);
    mix(&version, sizeof version);
  }
  return hash;
}

ModelOutput GraphProxNetImpl::heads(const ModelInputs& in, const torch::Tensor& a,
                                    const torch::Tensor& b, const model_detail::CellRows& cells,
                                    const torch::Tensor& readout) {
  const int64_t scenes = in.robot.size(0), n = in.robot.size(1);
  const int64_t h = in.node.size(2), w = in.node.size(3);
  const int64_t f = config_.width, r = config_.actor_radius, side = 2 * r + 1;
  // Window of robot i: rows y-r..y+r, columns x-r..x+r around its cell,
  // row-major; -1 (zero) outside the map and on obstacles.
  TORCH_CHECK(in.robot_cell.scalar_type() == torch::kInt64, "robot_cell must be int64");
  const torch::Tensor robot_cell = in.robot_cell.contiguous();
  const int64_t* cell = robot_cell.data_ptr<int64_t>();
  torch::Tensor index = torch::empty({scenes, n, side * side}, robot_cell.options());
  int64_t* ip = index.data_ptr<int64_t>();
  for (int64_t i = 0; i < scenes * n; ++i) {
    TORCH_CHECK(cell[i] >= 0 && cell[i] < h * w, "robot_cell ", cell[i], " is outside the grid");
    const int64_t scene = i / n, y = cell[i] / w, x = cell[i] % w;
    for (int64_t dy = -r; dy <= r; ++dy)
      for (int64_t dx = -r; dx <= r; ++dx, ++ip) {
        const int64_t yy = y + dy, xx = x + dx;
        *ip = yy < 0 || yy >= h || xx < 0 || xx >= w ? -1 : cells.row(scene, yy * w + xx);
      }
  }
  // [window, robot] [B, N, S * F + 11]; the robot's own embedding is the
  // window's centre.
  const torch::Tensor actor_in = gather_windows(a, b, index, in.robot);

  const torch::Tensor own = actor_in.narrow(2, (r * side + r) * f, f);
  const torch::Tensor illegal = in.action_mask == 0;
  const torch::Tensor first =
      actor_->forward(actor_in.view({scenes * n, -1})).view({scenes, n, kNumActions});
  ModelOutput out;
  out.logits = first.masked_fill(illegal, kMaskedLogit);
  const torch::Tensor robot = in.robot.contiguous();
  model_detail::IntentScratch scratch;
  for (int round = 0; round < config_.intent_rounds; ++round) {
    const torch::Tensor p = torch::softmax(out.logits.detach(), -1).contiguous();
    const bool last = round + 1 == config_.intent_rounds;
    if (last && in.choose) {
      out.logits = ranked_round(in, first, p, own, illegal, scratch, out.actions);
      break;
    }
    model_detail::IntentRows select;
    const torch::Tensor committed =
        last && in.committed.defined() ? in.committed.contiguous() : torch::Tensor();
    if (committed.defined()) select.committed = committed.data_ptr<int64_t>();
    torch::Tensor intents = torch::empty({scenes, n, 2 * side * side}, p.options());
    model_detail::intent_windows(p.data_ptr<float>(), cell, robot.data_ptr<float>(), scenes, n,
                                 robot.size(2), h, w, r, intents.data_ptr<float>(), scratch,
                                 select);
    torch::Tensor blocked = illegal;
    if (committed.defined() && in.reserve) {
      std::vector<int64_t> all(static_cast<size_t>(scenes * n));
      std::iota(all.begin(), all.end(), int64_t{0});
      blocked = with_reservations(illegal.reshape({scenes * n, kNumActions}), cell, robot,
                                  select.committed, h, w, all.data(), scenes * n, scratch)
                    .view({scenes, n, kNumActions});
    }
    const torch::Tensor x = torch::cat({intents, p, own, in.robot}, -1);
    out.logits = (first + intent_->forward(x.view({scenes * n, -1})).view({scenes, n, kNumActions}))
                     .masked_fill(blocked, kMaskedLogit);
  }
  if (config_.critic == CriticKind::kPerRobot) {
    const torch::Tensor state =
        torch::cat({readout.unsqueeze(1).expand({-1, n, -1}), own, in.robot}, -1);
    out.values = critic_->forward(state.view({scenes * n, -1})).view({scenes, n});
  } else {
    out.values = critic_->forward(readout).expand({scenes, n});
  }
  return out;
}

torch::Tensor GraphProxNetImpl::ranked_round(const ModelInputs& in, const torch::Tensor& first,
                                             const torch::Tensor& p, const torch::Tensor& own,
                                             const torch::Tensor& illegal,
                                             model_detail::IntentScratch& scratch,
                                             torch::Tensor& actions) {
  const int64_t scenes = in.robot.size(0), n = in.robot.size(1);
  const int64_t h = in.node.size(2), w = in.node.size(3);
  const int64_t r = config_.actor_radius, s = (2 * r + 1) * (2 * r + 1);
  const torch::Tensor robot = in.robot.contiguous();
  const torch::Tensor cells = in.robot_cell.contiguous();
  const int64_t* cell = cells.data_ptr<int64_t>();
  // A robot's window reads moves that end within r of it, so of the robots
  // that outrank it only those within r + 1 must have chosen first.
  std::vector<int32_t> wave(static_cast<size_t>(scenes * n));
  const int64_t waves = model_detail::rank_waves(cell, robot.data_ptr<float>(), scenes, n,
                                                 robot.size(2), h, w, r + 1, wave.data(), scratch);
  std::vector<std::vector<int64_t>> rows(static_cast<size_t>(waves));
  for (int64_t k = 0; k < scenes * n; ++k) rows[static_cast<size_t>(wave[k])].push_back(k);

  actions = torch::full({scenes, n}, -1, torch::kInt64);
  int64_t* chosen = actions.data_ptr<int64_t>();
  const torch::Tensor first_rows = first.reshape({scenes * n, kNumActions});
  const torch::Tensor illegal_rows = illegal.reshape({scenes * n, kNumActions});
  const torch::Tensor own_rows = own.reshape({scenes * n, -1});
  const torch::Tensor robot_rows = robot.reshape({scenes * n, -1});
  const torch::Tensor p_rows = p.reshape({scenes * n, kNumActions});
  torch::Tensor logits = torch::empty({scenes * n, kNumActions}, first.options());
  for (const std::vector<int64_t>& wave_rows : rows) {
    const int64_t count = static_cast<int64_t>(wave_rows.size());
    const torch::Tensor index =
        torch::from_blob(const_cast<int64_t*>(wave_rows.data()), {count}, torch::kInt64);
    torch::Tensor intents = torch::empty({count, 2 * s}, p.options());
    model_detail::intent_windows(p.data_ptr<float>(), cell, robot.data_ptr<float>(), scenes, n,
                                 robot.size(2), h, w, r, intents.data_ptr<float>(), scratch,
                                 {chosen, wave_rows.data(), count});
    const torch::Tensor x =
        torch::cat({intents, p_rows.index_select(0, index), own_rows.index_select(0, index),
                    robot_rows.index_select(0, index)},
                   -1);
    torch::Tensor blocked = illegal_rows.index_select(0, index);
    if (in.reserve)
      blocked =
          with_reservations(blocked, cell, robot, chosen, h, w, wave_rows.data(), count, scratch);
    const torch::Tensor l = (first_rows.index_select(0, index) + intent_->forward(x))
                                .masked_fill(blocked, kMaskedLogit);
    logits.index_copy_(0, index, l);
    (*in.choose)(l, wave_rows.data(), count, chosen);
    for (const int64_t k : wave_rows)
      TORCH_CHECK(chosen[k] >= 0 && chosen[k] < kNumActions, "the chooser left robot ", k % n,
                  " of scene ", k / n, " without a move 0..4");
  }
  return logits.view({scenes, n, kNumActions});
}

const char* to_string(MessagePassing mode) {
  switch (mode) {
    case MessagePassing::kDense:
      return "dense";
    case MessagePassing::kSparse:
      return "sparse";
    case MessagePassing::kLocal:
      return "local";
    case MessagePassing::kAuto:
      break;
  }
  return "auto";
}

int64_t parameter_count(torch::nn::Module& module) {
  int64_t count = 0;
  for (const auto& p : module.parameters()) count += p.numel();
  return count;
}

}  // namespace gp
