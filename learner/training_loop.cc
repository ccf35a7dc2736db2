#include "learner/training_loop.h"

#include <torch/torch.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "learner/rollout_batch.h"
#include "learner/trainer_state.h"
#include "model/make_model.h"
#include "model/policy_weights.h"
#include "util/clock.h"

namespace gp {

using graphprox::proto::Status;
using graphprox::proto::TrajectoryChunk;

namespace {

// Seeding must come before the network's initial weights are drawn.
ActorCritic seeded_model(const RunSetup& setup) {
  torch::manual_seed(setup.seed);
  return make_model(setup.model);
}

// The idle time after which a partial batch is trained on.
constexpr double kPartialBatchS = 0.5;

}  // namespace

TrainingLoop::TrainingLoop(const RunSetup& setup, FloorCache* floors)
    : setup_(setup),
      floors_(floors),
      model_(seeded_model(setup)),
      trainer_(std::make_unique<PpoTrainer>(model_, setup.map, setup.ppo, setup.seed,
                                            setup.model.features)),
      lag_chunks_(static_cast<size_t>(setup.ppo.max_policy_lag) + 2, 0) {
  trainer_->set_imitation(setup.imitation);
}

// The map a validated chunk was played on: null for the run's map.
std::shared_ptr<const GridMap> TrainingLoop::floor_of(const TrajectoryChunk& c) const {
  if (!c.has_floor()) return nullptr;
  if (!floors_) throw std::logic_error("TrainingLoop: a chunk with a floor, but no floor cache");
  if (auto map = floors_->find(c.map_hash())) return map;
  std::string error;  // forgotten since validation: rebuild it
  auto map = floors_->resolve(c.floor(), c.map_hash(), error);
  if (!map) throw std::logic_error("TrainingLoop: a validated floor does not rebuild: " + error);
  return map;
}

void TrainingLoop::start_from(const graphprox::proto::PolicyWeights& weights) {
  load_network_weights(weights, setup_.model, *model_);
}

void TrainingLoop::restore(const graphprox::proto::Checkpoint& c) {
  load_weights(c.weights(), setup_.model, *model_);
  restore_trainer_state(c, *trainer_);
  version_ = c.policy_version();
  updates_ = c.updates();
  chunks_trained_ = c.chunks_trained();
  wall_before_ = c.wall_s();
  episodes_.restore(c.recent_episodes(), c.episodes());
}

void TrainingLoop::save(graphprox::proto::Checkpoint& c) {
  c.set_policy_version(version_);
  *c.mutable_weights() = weights();
  save_trainer_state(*trainer_, c);
  c.set_updates(updates_);
  c.set_chunks_trained(chunks_trained_);
  c.set_wall_s(wall_s());
  c.set_episodes(episodes_.total());
  for (const auto& e : episodes_.recent()) *c.add_recent_episodes() = e;
  drops_.add_to(*c.mutable_dropped());
}

size_t TrainingLoop::batch_share() const {
  const int world = reducer_ ? reducer_->world_size() : 1;
  return static_cast<size_t>((setup_.ppo.batch_chunks + world - 1) / world);
}

void TrainingLoop::set_reducer(RankReducer* reducer) {
  reducer_ = reducer;
  trainer_->set_reducer(reducer);
}

std::vector<TrajectoryChunk> TrainingLoop::next_batch(IngestQueue& queue) const {
  std::vector<TrajectoryChunk> chunks = queue.pop(batch_share(), std::chrono::milliseconds(100));
  // Fewer chunks than a batch and none arriving: every actor is waiting
  // for this update (actor.collects_per_version), so train on what is here.
  if (chunks.empty() && queue.size() > 0 && seconds_since(queue.last_push()) > kPartialBatchS)
    chunks = queue.pop(queue.size(), std::chrono::milliseconds(0));
  return chunks;
}

void TrainingLoop::train_on(std::vector<TrajectoryChunk> chunks) {
  RolloutBatch batch(floors_ ? 0 : setup_.robots);
  double lag_sum = 0;
  lag_min_ = 1e18;
  lag_max_ = 0;
  uint64_t kept = 0;
  for (const TrajectoryChunk& c : chunks) {
    const uint64_t lag = version_ - std::min(version_, c.policy_version());
    ++lag_chunks_[std::min<uint64_t>(lag, lag_chunks_.size() - 1)];
    if (lag > static_cast<uint64_t>(setup_.ppo.max_policy_lag)) {
      drops_.add(DropReason::kStale);
      continue;
    }
    lag_sum += static_cast<double>(lag);
    lag_min_ = std::min(lag_min_, static_cast<double>(lag));
    lag_max_ = std::max(lag_max_, static_cast<double>(lag));
    batch.add(c, floor_of(c));
    ++kept;
    for (const auto& end : c.episode_ends()) {
      episodes_.add(end.metrics());
      if (reducer_ && reducer_->rank() != 0) new_episodes_.push_back(end.metrics());
    }
  }
  if (kept == 0) lag_min_ = lag_max_ = 0;
  // Ranks update together, also those left without a chunk.
  if (kept == 0 && !trainer_->distributed()) return;
  if (kept > 0) lag_mean_ = lag_sum / static_cast<double>(kept);
  const PpoStats stats = trainer_->update(batch);
  chunks_trained_ += kept;
  if (stats.transitions == 0) return;  // no rank had one
  last_ = stats;
  samples_since_status_ += static_cast<uint64_t>(last_.samples);
  ++updates_;
  ++version_;
}

void TrainingLoop::add_lag_chunks(const google::protobuf::RepeatedField<uint64_t>& more) {
  for (int k = 0; k < more.size() && k < static_cast<int>(lag_chunks_.size()); ++k)
    lag_chunks_[static_cast<size_t>(k)] += more.Get(k);
}

void TrainingLoop::end_status_period(double seconds) {
  samples_per_s_ = static_cast<double>(samples_since_status_) / seconds;
  samples_since_status_ = 0;
}

void TrainingLoop::report(Status& s) const {
  s.set_run_id(setup_.run_id);
  s.set_policy_version(version_);
  s.set_updates(updates_);
  s.set_env_steps(trainer_->env_steps());
  s.set_chunks_trained(chunks_trained_);
  s.set_samples_per_s(samples_per_s_);
  s.set_lag_min(lag_min_);
  s.set_lag_mean(lag_mean_);
  s.set_lag_max(lag_max_);
  for (const uint64_t n : lag_chunks_) s.add_lag_chunks(n);
  const EpisodeAverages e = episodes_.averages();
  // The last update's losses and the episode window's averages, as the
  // Status fields of the same names.
  using Setter = void (Status::*)(double);
  const std::pair<Setter, double> fields[] = {
      {&Status::set_policy_loss, last_.policy_loss},
      {&Status::set_value_loss, last_.value_loss},
      {&Status::set_entropy, last_.entropy},
      {&Status::set_approx_kl, last_.approx_kl},
      {&Status::set_clip_fraction, last_.clip_fraction},
      {&Status::set_explained_variance, last_.explained_variance},
      {&Status::set_grad_norm, last_.grad_norm},
      {&Status::set_learning_rate, trainer_->learning_rate()},
      {&Status::set_success_rate, e.success_rate},
      {&Status::set_all_success_rate, e.all_success_rate},
      {&Status::set_makespan, e.makespan},
      {&Status::set_collisions, e.collisions},
      {&Status::set_avg_path_length, e.avg_path_length},
      {&Status::set_episode_return, e.episode_return},
      {&Status::set_throughput, e.throughput},
      {&Status::set_walled_off, e.walled_off},
      {&Status::set_imitation_loss, last_.imitation_loss},
      {&Status::set_expert_agreement, last_.expert_agreement},
  };
  for (const auto& [set, value] : fields) (s.*set)(value);
  s.set_episodes(episodes_.total());
  s.set_wall_s(wall_s());
  s.set_env_step_budget(setup_.ppo.env_step_budget);
  drops_.add_to(*s.mutable_dropped());
}

graphprox::proto::PolicyWeights TrainingLoop::weights() const {
  return to_weights(*model_, setup_.model, version_);
}

double TrainingLoop::wall_s() const { return wall_before_ + seconds_since_start(); }

double TrainingLoop::seconds_since_start() const { return seconds_since(start_); }

}  // namespace gp
