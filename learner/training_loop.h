#pragma once
// What a learner trains: the network, its PPO trainer and the counters of
// the run (policy version, updates, chunks trained, episodes, wall time).
// The learner service feeds it batches of chunks from its queue and
// publishes what it reports; nothing here touches DDS or the run folder, so
// another learner rank can drive the same loop.
//
//   next_batch  ppo.batch_chunks chunks (its share of them with learner
//               ranks), or fewer when none arrived for 0.5 s (every actor
//               then waits for this update)
//   train_on    drops chunks older than ppo.max_policy_lag (stale, counted
//               here), adds the episodes the rest finished, one PPO update,
//               version + 1
//   report      the training half of a Status, stale drops included
// Not thread-safe: one thread drives it.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "checkpoint.pb.h"
#include "config/run_config.h"
#include "floors/floor_cache.h"
#include "learner/episode_window.h"
#include "learner/ingest_queue.h"
#include "learner/ppo_trainer.h"
#include "model/actor_critic.h"
#include "transport/drop_reason.h"
#include "wire.pb.h"

namespace gp {

class TrainingLoop {
 public:
  // Seeds LibTorch with setup.seed and builds a fresh network. With training
  // floors, `floors` holds the maps the chunks' floors were rebuilt into
  // (by the validator); it must outlive the loop.
  explicit TrainingLoop(const RunSetup& setup, FloorCache* floors = nullptr);

  // A new run from an exported policy's network weights; throws WeightsError
  // when they do not fit the config's network.
  void start_from(const graphprox::proto::PolicyWeights& weights);
  // A resumed run; throws WeightsError (model) or std::runtime_error
  // (trainer) when the checkpoint does not fit.
  void restore(const graphprox::proto::Checkpoint& checkpoint);
  // The loop's part of a checkpoint: weights, trainer, counters, episodes,
  // its drops (added into Checkpoint.dropped).
  void save(graphprox::proto::Checkpoint& checkpoint);

  // Trains as one of the ranks `reducer` joins (learner/rank_reducer.h):
  // train_on() is then a collective call, made by every rank, with or
  // without chunks.
  void set_reducer(RankReducer* reducer);
  // Chunks per update for this rank: ppo.batch_chunks over the ranks, rounded up.
  size_t batch_share() const;
  std::vector<graphprox::proto::TrajectoryChunk> next_batch(IngestQueue& queue) const;
  void train_on(std::vector<graphprox::proto::TrajectoryChunk> chunks);
  // Episodes that another rank's chunks finished (rank 0 keeps the window).
  void add_episode(const graphprox::proto::EpisodeSummary& e) { episodes_.add(e); }
  // Ranks other than 0: the episodes this rank's chunks finished since the
  // last take (rank 0 keeps its own in its window).
  std::vector<graphprox::proto::EpisodeSummary> take_new_episodes() {
    return std::exchange(new_episodes_, {});
  }
  uint64_t chunks_trained() const { return chunks_trained_; }
  // Chunks by lag since this process started (Status.lag_chunks).
  const std::vector<uint64_t>& lag_chunks() const { return lag_chunks_; }
  // Another rank's, added to this loop's (rank 0 reports the run's).
  void add_lag_chunks(const google::protobuf::RepeatedField<uint64_t>& more);
  // The loop's drops (stale) added into `out`, by name.
  void add_drops_to(std::map<std::string, uint64_t>& out) const { drops_.add_to(out); }
  const PpoTiming& timing() const { return trainer_->timing(); }

  // Samples per second over the `seconds` since the last call.
  void end_status_period(double seconds);
  void report(graphprox::proto::Status& status) const;

  graphprox::proto::PolicyWeights weights() const;
  ActorCriticImpl& network() { return *model_; }
  uint64_t version() const { return version_; }
  uint64_t updates() const { return updates_; }
  uint64_t env_steps() const { return trainer_->env_steps(); }
  const EpisodeWindow& episodes() const { return episodes_; }
  // This process's training time plus that of the legs it resumed.
  double wall_s() const;
  double seconds_since_start() const;

 private:
  std::shared_ptr<const GridMap> floor_of(const graphprox::proto::TrajectoryChunk& c) const;

  const RunSetup& setup_;
  FloorCache* floors_;
  RankReducer* reducer_ = nullptr;
  ActorCritic model_;
  std::unique_ptr<PpoTrainer> trainer_;
  EpisodeWindow episodes_;
  std::vector<graphprox::proto::EpisodeSummary> new_episodes_;  // with ranks
  PpoStats last_;
  DropCounts drops_;  // stale
  uint64_t version_ = 0, updates_ = 0, chunks_trained_ = 0;
  double wall_before_ = 0.0;  // training time of earlier legs (resume)
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  // Samples-per-second over the last status period, and lag over the last update.
  uint64_t samples_since_status_ = 0;
  double lag_min_ = 0, lag_mean_ = 0, lag_max_ = 0;
  // Chunks by policy lag since this process started; the last entry counts
  // the stale ones (Status.lag_chunks).
  std::vector<uint64_t> lag_chunks_;
  double samples_per_s_ = 0;
};

}  // namespace gp
