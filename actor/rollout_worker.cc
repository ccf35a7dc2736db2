#include "actor/rollout_worker.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "modelspec/model_proto.h"
#include "util/rng.h"

namespace gp {
namespace {

namespace pb = graphprox::proto;

// Reset attempts before giving up on a task source whose episodes are over
// at once (every robot starting on its goal).
constexpr int kMaxTrivialResets = 1000;

RolloutOptions options_for(const RunSetup& setup, uint32_t actor_id, FeatureSpec features) {
  RolloutOptions o;
  o.actor_id = actor_id;
  o.num_envs = setup.actor.envs;
  o.chunk_steps = setup.actor.chunk_steps;
  o.seed = derive_seed(setup.seed, actor_id);
  o.features = features;
  o.model_hash = model_fingerprint(setup.model);
  return o;
}

template <typename T>
void copy_into(google::protobuf::RepeatedField<T>* field, int at, const T* src, int count) {
  std::copy(src, src + count, field->mutable_data() + at);
}

void fill_summary(const EpisodeMetrics& m, double return_sum, pb::EpisodeSummary* out) {
  out->set_robots(static_cast<uint32_t>(m.robots));
  out->set_arrived(static_cast<uint32_t>(m.arrived));
  out->set_steps(static_cast<uint32_t>(m.steps));
  out->set_makespan(static_cast<uint32_t>(m.makespan));
  out->set_sum_of_costs(static_cast<uint64_t>(m.sum_of_costs));
  out->set_collisions(static_cast<uint64_t>(m.collisions()));
  out->set_moves_of_arrived(static_cast<uint64_t>(m.moves_of_arrived));
  out->set_goals_reached(static_cast<uint64_t>(m.goals_reached));
  out->set_mean_return(m.robots ? return_sum / m.robots : 0.0);
}

}  // namespace

RolloutWorker::RolloutWorker(std::shared_ptr<const GridMap> map, SimConfig sim,
                             std::unique_ptr<TaskSource> tasks, RolloutOptions options)
    : options_(options),
      map_(map),
      sims_(map, sim, std::move(tasks), std::max(options.num_envs, 1), derive_seed(options.seed, 1),
            /*auto_reset=*/false),
      featuriser_(map, options.features),
      generator_(at::detail::createCPUGenerator(derive_seed(options.seed, 2))),
      k_(sims_.num_envs()),
      n_(sims_.num_robots()) {
  if (options.num_envs < 1 || options.chunk_steps < 1) {
    throw std::invalid_argument("RolloutWorker: num_envs and chunk_steps must be at least 1, got " +
                                std::to_string(options.num_envs) + " and " +
                                std::to_string(options.chunk_steps));
  }
  const size_t kn = static_cast<size_t>(k_) * n_;
  actions_.assign(kn, 0);
  log_probs_.assign(kn, 0.0f);
  values_.assign(kn, 0.0f);
  episode_return_.assign(static_cast<size_t>(k_), 0.0);
  sampled_ = torch::zeros({static_cast<int64_t>(kn), 1}, torch::kInt64);
  chunks_.resize(static_cast<size_t>(k_));
  for (int k = 0; k < k_; ++k) reset_env(k);
}

RolloutWorker::RolloutWorker(const RunSetup& setup, uint32_t actor_id, FeatureSpec features)
    : RolloutWorker(setup.map, setup.sim,
                    setup.make_tasks(derive_seed(derive_seed(setup.seed, actor_id), 0)),
                    options_for(setup, actor_id, features)) {}

void RolloutWorker::set_policy(ActorCritic model, uint64_t version) {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_model_ = std::move(model);
  pending_version_ = version;
}

bool RolloutWorker::has_policy() const {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  return pending_model_ != nullptr || model_ != nullptr;
}

uint64_t RolloutWorker::policy_version() const {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  return pending_model_ ? pending_version_ : version_;
}

void RolloutWorker::take_pending_policy() {
  std::lock_guard<std::mutex> lock(pending_mutex_);
  if (!pending_model_) return;
  model_ = std::move(pending_model_);
  pending_model_ = nullptr;
  version_ = pending_version_;
}

void RolloutWorker::reset_env(int k) {
  for (int attempt = 0; attempt < kMaxTrivialResets; ++attempt) {
    sims_.reset_env(k);
    if (!sims_.env(k).over()) {
      episode_return_[static_cast<size_t>(k)] = 0.0;
      return;
    }
  }
  throw std::runtime_error("RolloutWorker: every task is over at its start (robots on goals)");
}

void RolloutWorker::start_chunks() {
  const int t_steps = options_.chunk_steps;
  const int states = (t_steps + 1) * n_, steps = t_steps * n_;
  for (int k = 0; k < k_; ++k) {
    pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(k)];
    c.Clear();
    c.set_actor_id(options_.actor_id);
    c.set_env_id(static_cast<uint32_t>(k));
    c.set_policy_version(version_);
    c.set_map_hash(map_->fingerprint());
    c.set_model_hash(options_.model_hash);
    c.set_num_robots(static_cast<uint32_t>(n_));
    c.set_steps(static_cast<uint32_t>(t_steps));
    c.set_first_episode_step(static_cast<uint32_t>(sims_.env(k).t()));
    c.mutable_positions()->Resize(states, 0);
    c.mutable_goals()->Resize(states, 0);
    c.mutable_done()->assign(static_cast<size_t>(states), '\0');
    c.mutable_actions()->assign(static_cast<size_t>(steps), '\0');
    c.mutable_log_probs()->Resize(steps, 0.0f);
    c.mutable_values()->Resize(steps, 0.0f);
    c.mutable_rewards()->Resize(steps, 0.0f);
  }
}

void RolloutWorker::record_states(int t) {
  for (int k = 0; k < k_; ++k) {
    const WarehouseSim& env = sims_.env(k);
    pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(k)];
    copy_into(c.mutable_positions(), t * n_, env.positions(), n_);
    copy_into(c.mutable_goals(), t * n_, env.goals(), n_);
    std::copy(env.done(), env.done() + n_, c.mutable_done()->begin() + t * n_);
  }
}

void RolloutWorker::infer() {
  featuriser_.featurise(sims_, features_);
  const ModelOutput out = model_->forward(wrap_inputs(features_, featuriser_.map_tensors()));
  const torch::Tensor log_p = torch::log_softmax(out.logits.reshape({k_ * n_, kNumActions}), 1);
  torch::multinomial_out(sampled_, log_p.exp(), 1, /*replacement=*/false, generator_);
  const torch::Tensor chosen = log_p.gather(1, sampled_).contiguous();
  const torch::Tensor values = out.values.contiguous();
  const int64_t* a = sampled_.data_ptr<int64_t>();
  const float* lp = chosen.data_ptr<float>();
  const float* v = values.data_ptr<float>();
  for (size_t k = 0; k < actions_.size(); ++k) {
    actions_[k] = static_cast<uint8_t>(a[k]);
    log_probs_[k] = lp[k];
    values_[k] = v[k];
  }
}

void RolloutWorker::record_step(int t) {
  for (int k = 0; k < k_; ++k) {
    const WarehouseSim& env = sims_.env(k);
    pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(k)];
    const size_t from = static_cast<size_t>(k) * n_;
    std::copy(actions_.begin() + from, actions_.begin() + from + n_,
              c.mutable_actions()->begin() + t * n_);
    copy_into(c.mutable_log_probs(), t * n_, log_probs_.data() + from, n_);
    copy_into(c.mutable_values(), t * n_, values_.data() + from, n_);
    copy_into(c.mutable_rewards(), t * n_, env.rewards(), n_);
    double& ret = episode_return_[static_cast<size_t>(k)];
    for (int i = 0; i < n_; ++i) ret += env.rewards()[i];
    if (!sims_.ended()[k]) continue;
    pb::EpisodeEnd* end = c.add_episode_ends();
    end->set_step(static_cast<uint32_t>(t));
    end->set_truncated(std::any_of(env.done(), env.done() + n_, [](uint8_t d) { return !d; }));
    end->mutable_final_positions()->Add(env.positions(), env.positions() + n_);
    end->mutable_final_goals()->Add(env.goals(), env.goals() + n_);
    end->mutable_final_done()->assign(reinterpret_cast<const char*>(env.done()),
                                      static_cast<size_t>(n_));
    fill_summary(env.metrics(), ret, end->mutable_metrics());
    ++episodes_;
    reset_env(k);
  }
}

const std::vector<pb::TrajectoryChunk>& RolloutWorker::collect() {
  take_pending_policy();
  if (!model_) throw std::logic_error("RolloutWorker::collect: no policy yet (set_policy)");
  torch::NoGradGuard no_grad;
  start_chunks();
  for (int t = 0; t < options_.chunk_steps; ++t) {
    record_states(t);
    infer();
    sims_.step(actions_.data());
    record_step(t);
    env_steps_ += static_cast<uint64_t>(k_);
  }
  record_states(options_.chunk_steps);
  return chunks_;
}

}  // namespace gp
