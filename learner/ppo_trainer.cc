#include "learner/ppo_trainer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>

#include "learner/gae.h"
#include "learner/learning_rate.h"
#include "util/clock.h"

namespace gp {
namespace {

constexpr int kPrepareScenes = 64;  // scenes per no-grad critic pass

torch::Tensor masked_mean(const torch::Tensor& x, const torch::Tensor& mask,
                          const torch::Tensor& count) {
  return (x * mask).sum() / count;
}

// Explained variance of `target` by `pred` over the active entries.
double explained_variance(const std::vector<float>& pred, const std::vector<float>& target,
                          const std::vector<uint8_t>& active) {
  double n = 0, sum_t = 0, sum_t2 = 0, sum_e = 0, sum_e2 = 0;
  for (size_t k = 0; k < target.size(); ++k) {
    if (!active[k]) continue;
    const double e = target[k] - pred[k];
    n += 1;
    sum_t += target[k];
    sum_t2 += static_cast<double>(target[k]) * target[k];
    sum_e += e;
    sum_e2 += e * e;
  }
  if (n < 2) return 0.0;
  const double var_t = sum_t2 / n - (sum_t / n) * (sum_t / n);
  const double var_e = sum_e2 / n - (sum_e / n) * (sum_e / n);
  return var_t > 1e-12 ? 1.0 - var_e / var_t : 0.0;
}

}  // namespace

PpoTrainer::PpoTrainer(ActorCritic model, std::shared_ptr<const GridMap> map,
                       const PpoConfig& config, uint64_t seed, FeatureSpec features)
    : model_(std::move(model)),
      config_(config),
      features_spec_(features),
      featuriser_(std::move(map), features),
      optimizer_(model_->parameters(),
                 torch::optim::AdamOptions(config.learning_rate).eps(config.adam_eps)),
      rng_(seed) {}

double PpoTrainer::learning_rate() const { return scheduled_learning_rate(config_, env_steps_); }

float PpoTrainer::to_model_units(float v) const {
  return config_.value_norm ? value_norm_.normalise(v) : v;
}
float PpoTrainer::from_model_units(float v) const {
  return config_.value_norm ? value_norm_.denormalise(v) : v;
}

Featuriser& PpoTrainer::featuriser_for(const RolloutBatch& b, int floor) {
  if (floor < 0) return featuriser_;
  const auto& map = b.floors()[static_cast<size_t>(floor)];
  auto& slot = floor_featurisers_[map.get()];
  if (!slot) slot = std::make_unique<Featuriser>(map, features_spec_);
  return *slot;
}

// Featurisers (and their distance tables) of floors this batch does not use.
void PpoTrainer::forget_other_floors(const RolloutBatch& b) {
  for (auto it = floor_featurisers_.begin(); it != floor_featurisers_.end();) {
    const bool used = std::any_of(b.floors().begin(), b.floors().end(),
                                  [&](const auto& m) { return m.get() == it->first; });
    it = used ? std::next(it) : floor_featurisers_.erase(it);
  }
}

ModelOutput PpoTrainer::forward_scenes(const RolloutBatch& b, const int32_t* scenes, int count,
                                       FeatureBatch& features, int64_t* moves) {
  Featuriser& featuriser = featuriser_for(b, b.scene_floor(scenes[0]));
  auto t0 = std::chrono::steady_clock::now();
  views_.resize(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k) views_[k] = b.scene(scenes[k]);
  featuriser.featurise(views_.data(), count, features);
  timing_.featurise_s += seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  ModelInputs in = wrap_inputs(features, featuriser.map_tensors());
  if (moves && model_->ranked()) {
    in.committed = torch::from_blob(moves, {count, b.scene_robots(scenes[0])}, torch::kInt64);
    in.reserve = model_->reserved();
  }
  ModelOutput out = model_->forward(in);
  (torch::GradMode::is_enabled() ? timing_.forward_s : timing_.prepare_forward_s) +=
      seconds_since(t0);
  return out;
}

PreparedBatch PpoTrainer::prepare(const RolloutBatch& b) {
  forget_other_floors(b);
  const size_t entries = static_cast<size_t>(b.robot_entries());
  // Values of every scene, in reward units, at scene_at[s].
  std::vector<size_t> scene_at(static_cast<size_t>(b.num_scenes()) + 1, 0);
  for (int s = 0; s < b.num_scenes(); ++s) scene_at[s + 1] = scene_at[s] + b.scene_robots(s);
  std::vector<float> scene_values(scene_at.back());
  {
    torch::NoGradGuard no_grad;
    std::vector<int32_t> ids(static_cast<size_t>(b.num_scenes()));
    std::iota(ids.begin(), ids.end(), 0);
    // Runs of consecutive scenes on one floor with one robot count.
    for (int s = 0; s < b.num_scenes();) {
      int count = 1;
      while (count < kPrepareScenes && s + count < b.num_scenes() &&
             b.scene_floor(s + count) == b.scene_floor(s) &&
             b.scene_robots(s + count) == b.scene_robots(s)) {
        ++count;
      }
      const torch::Tensor v =
          forward_scenes(b, ids.data() + s, count, features_).values.contiguous();
      const float* data = v.data_ptr<float>();
      for (size_t k = 0; k < scene_at[s + count] - scene_at[s]; ++k) {
        scene_values[scene_at[s] + k] = from_model_units(data[k]);
      }
      s += count;
    }
  }
  PreparedBatch p;
  p.batch = &b;
  p.old_values.resize(entries);
  std::vector<float> next_values(entries);
  for (int j = 0; j < b.num_transitions(); ++j) {
    const size_t n = static_cast<size_t>(b.robots_of(j));
    const auto at = static_cast<ptrdiff_t>(b.robot_begin[j]);
    const float* v = scene_values.data() + scene_at[b.state_scene[j]];
    const float* nv = scene_values.data() + scene_at[b.next_scene[j]];
    std::copy(v, v + n, p.old_values.begin() + at);
    std::copy(nv, nv + n, next_values.begin() + at);
  }
  const auto gae_start = std::chrono::steady_clock::now();
  p.advantages.resize(entries);
  p.returns.resize(entries);
  GaeInputs in;
  in.transitions = b.num_transitions();
  in.robot_begin = b.robot_begin.data();
  in.rewards = b.rewards.data();
  in.values = p.old_values.data();
  in.next_values = next_values.data();
  in.active = b.active.data();
  in.terminal = b.terminal.data();
  in.breaks = b.breaks.data();
  compute_gae(in, static_cast<float>(config_.gamma), static_cast<float>(config_.gae_lambda),
              p.advantages.data(), p.returns.data());
  p.explained_variance = explained_variance(p.old_values, p.returns, b.active);
  if (config_.value_norm) {
    std::array<double, 3> sums = ValueNorm::sums(p.returns.data(), b.active.data(), entries);
    if (reducer_) reducer_->sum(sums.data(), sums.size());
    value_norm_.update_from_sums(sums[0], sums[1], sums[2]);
  }
  timing_.gae_s += seconds_since(gae_start);
  return p;
}

PpoTrainer::Losses PpoTrainer::losses(const PreparedBatch& p,
                                      const std::vector<int32_t>& transitions) {
  const RolloutBatch& b = *p.batch;
  // One forward pass per floor and robot count; entries keep that order.
  std::map<std::pair<int, int>, std::vector<int32_t>> groups;
  size_t total = 0;
  for (const int32_t j : transitions) {
    groups[{b.scene_floor(b.state_scene[j]), b.robots_of(j)}].push_back(j);
    total += static_cast<size_t>(b.robots_of(j));
  }
  std::vector<int64_t> actions(total), expert(total);
  std::vector<float> old_logp(total), adv(total), target(total), old_value(total), mask(total),
      expert_mask(total), expert_weight(total);
  const double pibt_weight = imitation_.pibt_label_coef();
  size_t dst = 0;
  for (const auto& [key, js] : groups) {
    const int n = key.second;
    for (const int32_t j : js) {
      for (int i = 0; i < n; ++i, ++dst) {
        const size_t src = static_cast<size_t>(b.robot_begin[j]) + i;
        actions[dst] = b.actions[src];
        old_logp[dst] = b.log_probs[src];
        adv[dst] = p.advantages[src];
        target[dst] = to_model_units(p.returns[src]);
        old_value[dst] = to_model_units(p.old_values[src]);
        mask[dst] = b.active[src] ? 1.0f : 0.0f;
        const bool labelled = b.active[src] && b.expert[src] != RolloutBatch::kNoExpert;
        expert[dst] = labelled ? b.expert[src] : 0;
        expert_mask[dst] = labelled ? 1.0f : 0.0f;
        expert_weight[dst] =
            static_cast<float>((b.expert_planned[src] ? imitation_.loss_coef : pibt_weight) *
                               (b.held[src] ? imitation_.held_label_factor : 1.0));
      }
    }
  }
  // With ranks: the counts and the advantages' moments of the union minibatch.
  double count_all = 0, adv_mean = 0, adv_std = 0, expert_count_all = 0;
  if (reducer_) {
    double moments[3] = {0, 0, 0};
    for (size_t k = 0; k < total; ++k) {
      moments[0] += mask[k];
      moments[1] += static_cast<double>(mask[k]) * adv[k];
      moments[2] += expert_mask[k];
    }
    reducer_->sum(moments, 3);
    count_all = std::max(moments[0], 1.0);
    expert_count_all = std::max(moments[2], 1.0);
    adv_mean = moments[1] / count_all;
    double square = 0;
    for (size_t k = 0; k < total; ++k)
      square += mask[k] * (adv[k] - adv_mean) * (adv[k] - adv_mean);
    reducer_->sum(&square, 1);
    adv_std = std::sqrt(square / count_all);
  }
  if (total == 0) {  // a rank without transitions in this minibatch
    Losses l;
    l.total = l.policy = l.value = l.entropy = l.approx_kl = l.clip_fraction = l.imitation =
        l.agreement = torch::zeros({});
    return l;
  }
  std::vector<torch::Tensor> logits_parts, value_parts;
  if (group_features_.size() < groups.size()) group_features_.resize(groups.size());
  size_t g = 0;
  std::vector<int32_t> scenes;
  size_t first_move = 0;  // the group's moves in `actions`
  for (const auto& [key, js] : groups) {
    const int n = key.second, m = static_cast<int>(js.size());
    scenes.clear();
    for (const int32_t j : js) scenes.push_back(b.state_scene[j]);
    const ModelOutput out =
        forward_scenes(b, scenes.data(), m, group_features_[g++], actions.data() + first_move);
    first_move += static_cast<size_t>(m) * n;
    logits_parts.push_back(out.logits.reshape({static_cast<int64_t>(m) * n, kNumActions}));
    value_parts.push_back(out.values.reshape({static_cast<int64_t>(m) * n}));
  }
  // Autograd keeps some of these for backward(), after the locals are gone:
  // copy them into tensors that own their memory.
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  const auto i64 = torch::TensorOptions().dtype(torch::kInt64);
  const auto rows = static_cast<int64_t>(total);
  const auto tensor = [&](std::vector<float>& v) {
    return torch::from_blob(v.data(), {rows}, f32).clone();
  };
  const torch::Tensor logits = torch::cat(logits_parts, 0);
  const torch::Tensor values = torch::cat(value_parts, 0);
  const torch::Tensor t_mask = tensor(mask);
  torch::Tensor t_adv = tensor(adv);
  torch::Tensor count;
  if (reducer_) {
    count = torch::full({}, count_all, f32);
    t_adv = (t_adv - adv_mean) / (adv_std + 1e-8);
  } else {
    count = t_mask.sum().clamp_min(1.0);
    const torch::Tensor mean = masked_mean(t_adv, t_mask, count);
    const torch::Tensor var = masked_mean((t_adv - mean).pow(2), t_mask, count);
    t_adv = (t_adv - mean) / (var.sqrt() + 1e-8);
  }
  const torch::Tensor logp_all = torch::log_softmax(logits, -1);
  const torch::Tensor t_actions = torch::from_blob(actions.data(), {rows, 1}, i64).clone();
  const torch::Tensor logp = logp_all.gather(1, t_actions).squeeze(1);
  const torch::Tensor log_ratio = logp - tensor(old_logp);
  const torch::Tensor ratio = log_ratio.exp();
  const double c = config_.clip;
  const torch::Tensor surrogate = torch::min(ratio * t_adv, ratio.clamp(1.0 - c, 1.0 + c) * t_adv);
  Losses l;
  l.policy = -masked_mean(surrogate, t_mask, count);
  const torch::Tensor t_target = tensor(target);
  torch::Tensor value_err = (values - t_target).pow(2);
  if (config_.value_clip > 0.0) {
    const torch::Tensor old = tensor(old_value);
    const torch::Tensor clipped =
        old + (values - old).clamp(-config_.value_clip, config_.value_clip);
    value_err = torch::max(value_err, (clipped - t_target).pow(2));
  }
  l.value = 0.5 * masked_mean(value_err, t_mask, count);
  l.entropy = masked_mean(-(logp_all.exp() * logp_all).sum(-1), t_mask, count);
  const double ppo_weight = imitation_.enabled() ? imitation_.ppo_coef : 1.0;
  l.total = ppo_weight * l.policy + config_.value_coef * l.value - config_.entropy_coef * l.entropy;
  if (imitation_.enabled()) {
    const torch::Tensor t_expert = torch::from_blob(expert.data(), {rows, 1}, i64).clone();
    // A label on a cell a robot above took (reserved decoding) has no
    // probability to raise: left out.
    const torch::Tensor e_mask =
        tensor(expert_mask) *
        (logits.detach().gather(1, t_expert).squeeze(1) > kMaskedLogit / 2).to(torch::kFloat32);
    const torch::Tensor e_count =
        reducer_ ? torch::full({}, expert_count_all, f32) : e_mask.sum().clamp_min(1.0);
    const torch::Tensor expert_logp = logp_all.gather(1, t_expert).squeeze(1);
    l.imitation = -masked_mean(expert_logp, e_mask, e_count);
    // Each label pulls with its source's weight (imitation.pibt_loss_coef),
    // a held robot's the more (imitation.held_label_factor).
    l.total = l.total - masked_mean(expert_logp * tensor(expert_weight), e_mask, e_count);
    torch::NoGradGuard no_grad;
    const torch::Tensor agree = (logits.argmax(1) == t_expert.squeeze(1)).to(torch::kFloat32);
    l.agreement = masked_mean(agree, e_mask, e_count);
  } else {
    l.imitation = torch::zeros({});
    l.agreement = torch::zeros({});
  }
  {
    torch::NoGradGuard no_grad;
    l.approx_kl = masked_mean((ratio - 1.0) - log_ratio, t_mask, count);
    l.clip_fraction = masked_mean(((ratio - 1.0).abs() > c).to(torch::kFloat32), t_mask, count);
  }
  return l;
}

PpoStats PpoTrainer::optimise(const PreparedBatch& p) {
  const RolloutBatch& b = *p.batch;
  PpoStats stats;
  stats.learning_rate = learning_rate();
  stats.explained_variance = p.explained_variance;
  stats.samples = b.active_samples();
  const int j_count = b.num_transitions();
  double most = j_count;  // transitions of the rank with the most
  if (reducer_) reducer_->max(&most, 1);
  if (most == 0) return stats;
  for (auto& group : optimizer_.param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(stats.learning_rate);
  }
  const int parts = std::min(config_.minibatches, static_cast<int>(most));
  const double max_norm =
      config_.max_grad_norm > 0.0 ? config_.max_grad_norm : std::numeric_limits<double>::infinity();
  std::vector<int32_t> order(static_cast<size_t>(j_count));
  std::vector<int32_t> part;
  for (int epoch = 0; epoch < config_.epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    for (int k = j_count - 1; k > 0; --k) {
      std::swap(order[k], order[rng_.below(static_cast<uint32_t>(k + 1))]);
    }
    const bool last = epoch + 1 == config_.epochs;
    for (int q = 0; q < parts; ++q) {
      const int lo = static_cast<int>(static_cast<int64_t>(j_count) * q / parts);
      const int hi = static_cast<int>(static_cast<int64_t>(j_count) * (q + 1) / parts);
      part.assign(order.begin() + lo, order.begin() + hi);
      const auto t0 = std::chrono::steady_clock::now();
      const double inside_before = timing_.featurise_s + timing_.forward_s;
      Losses l = losses(p, part);
      const double inside = timing_.featurise_s + timing_.forward_s - inside_before;
      const auto t1 = std::chrono::steady_clock::now();
      optimizer_.zero_grad();
      if (l.total.requires_grad()) l.total.backward();
      const auto t2 = std::chrono::steady_clock::now();
      if (reducer_) reducer_->sum_gradients(model_->parameters());
      const double norm = torch::nn::utils::clip_grad_norm_(model_->parameters(), max_norm);
      optimizer_.step();
      timing_.backward_s += std::chrono::duration<double>(t2 - t1).count();
      timing_.optimiser_s += seconds_since(t2);
      // losses() timed its featurising and forward passes; the rest is the loss.
      timing_.loss_s += std::chrono::duration<double>(t1 - t0).count() - inside;
      if (!last) continue;
      stats.policy_loss += l.policy.item<double>() / parts;
      stats.value_loss += l.value.item<double>() / parts;
      stats.entropy += l.entropy.item<double>() / parts;
      stats.approx_kl += l.approx_kl.item<double>() / parts;
      stats.clip_fraction += l.clip_fraction.item<double>() / parts;
      stats.grad_norm += norm / parts;
      stats.imitation_loss += l.imitation.item<double>() / parts;
      stats.expert_agreement += l.agreement.item<double>() / parts;
    }
  }
  if (reducer_) {
    // Each rank's losses are its share of the union's (divided by the union's counts).
    double shares[] = {stats.policy_loss,      stats.value_loss,
                       stats.entropy,          stats.approx_kl,
                       stats.clip_fraction,    stats.imitation_loss,
                       stats.expert_agreement, static_cast<double>(stats.samples)};
    reducer_->sum(shares, std::size(shares));
    stats.policy_loss = shares[0];
    stats.value_loss = shares[1];
    stats.entropy = shares[2];
    stats.approx_kl = shares[3];
    stats.clip_fraction = shares[4];
    stats.imitation_loss = shares[5];
    stats.expert_agreement = shares[6];
    stats.samples = static_cast<int64_t>(shares[7]);
  }
  return stats;
}

PpoStats PpoTrainer::evaluate(const PreparedBatch& p) {
  torch::NoGradGuard no_grad;
  std::vector<int32_t> all(static_cast<size_t>(p.batch->num_transitions()));
  std::iota(all.begin(), all.end(), 0);
  PpoStats stats;
  stats.learning_rate = learning_rate();
  stats.explained_variance = p.explained_variance;
  stats.samples = p.batch->active_samples();
  if (all.empty()) return stats;
  const Losses l = losses(p, all);
  stats.policy_loss = l.policy.item<double>();
  stats.value_loss = l.value.item<double>();
  stats.entropy = l.entropy.item<double>();
  stats.approx_kl = l.approx_kl.item<double>();
  stats.clip_fraction = l.clip_fraction.item<double>();
  stats.imitation_loss = l.imitation.item<double>();
  stats.expert_agreement = l.agreement.item<double>();
  return stats;
}

PpoStats PpoTrainer::update(const RolloutBatch& batch) {
  timing_ = {};
  double transitions = batch.num_transitions();
  if (reducer_) reducer_->sum(&transitions, 1);
  if (transitions == 0) return {};
  const PreparedBatch p = prepare(batch);
  PpoStats stats = optimise(p);
  stats.transitions = static_cast<int64_t>(transitions);
  env_steps_ += static_cast<uint64_t>(transitions);
  if (reducer_) timing_.allreduce_s = reducer_->take_seconds();
  return stats;
}

}  // namespace gp
