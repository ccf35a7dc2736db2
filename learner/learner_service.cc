#include "learner/learner_service.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>

#include "config/run_config.h"
#include "learner/actor_roster.h"
#include "learner/checkpoint_store.h"
#include "learner/chunk_ingest.h"
#include "learner/ingest_queue.h"
#include "learner/learner_checkpoint.h"
#include "learner/rank_exchange.h"
#include "learner/receive_thread.h"
#include "learner/rival_learners.h"
#include "learner/run_dir.h"
#include "learner/run_end.h"
#include "learner/training_loop.h"
#include "modelspec/model_proto.h"
#include "policy/export_policy.h"
#include "transport/dds_node.h"
#include "transport/drop_reason.h"
#include "transport/stop_signals.h"
#include "util/clock.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;
using graphprox::proto::Status;

// How long a starting learner listens for another learner's status before
// it publishes anything (discovery on loopback takes well under a second).
constexpr double kRivalWaitS = 1.5;
// How often a learner without data says what it waits for.
constexpr double kWaitNoteS = 5.0;

// Wires the parts together on DDS: the receive thread fills the ingest and
// the roster, the training loop trains on the queue, and this class
// publishes weights and statuses, checkpoints, and ends the run.
class Learner {
 public:
  explicit Learner(const LearnerOptions& o)
      : options_(o),
        setup_(load_training_config(o.config_path)),
        run_dir_(o.run_dir),
        store_(run_dir_.path(), o.keep_checkpoints),
        queue_(std::max<size_t>(4 * static_cast<size_t>(setup_.ppo.batch_chunks), 64)),
        ingest_(run_chunk_validator(setup_, &floors_), queue_),
        roster_(o.actor_timeout_s),
        loop_(setup_, &floors_) {
    transport::apply_environment_overrides(setup_.transport);
    check_rank_options(o.ranks);
    ingest_.set_rank(static_cast<uint32_t>(o.ranks.rank),
                     static_cast<uint32_t>(o.ranks.world_size));
    // The other ranks take rank 0's starting state (RankExchange::share_start).
    if (lead()) init_policy_json_ = start_training(o, store_, setup_.run_id, loop_, ingest_);
  }

  int run();

 private:
  bool lead() const { return options_.ranks.rank == 0; }
  void join_ranks();
  // The run goes on when no rank saw an end (a collective with ranks).
  std::optional<std::string> agreed_end();
  // Whether this update happens: some rank has chunks (a collective with ranks).
  bool agreed_batch(bool have_chunks);
  graphprox::proto::Checkpoint checkpoint();
  void publish_weights();
  Status status(graphprox::proto::LearnerPhase phase);
  void publish_status(graphprox::proto::LearnerPhase phase);
  std::optional<std::string> end_reason_now() const;
  void note_waiting();

  LearnerOptions options_;
  LearnerIdentity identity_ = this_learner(options_.run_dir);
  RunSetup setup_;
  RunDir run_dir_;
  CheckpointStore store_;
  IngestQueue queue_;
  FloorCache floors_;  // training floors met in chunks; before ingest_, which uses it
  ChunkIngest ingest_;
  ActorRoster roster_;
  TrainingLoop loop_;
  std::string init_policy_json_;  // <run dir>/init_policy.json of a run started from a policy
  std::unique_ptr<transport::DdsNode> node_;
  std::unique_ptr<transport::WeightsWriter> weights_;
  std::unique_ptr<transport::StatusWriter> status_;
  std::unique_ptr<ReceiveThread> receiver_;
  std::unique_ptr<LearnerRanks> ranks_;
  std::unique_ptr<RankExchange> exchange_;
  uint64_t exchanges_ = 0;  // updates reported among the ranks
};

void Learner::join_ranks() {
  const RankOptions& r = options_.ranks;
  spdlog::info("learner rank {} of {}: joining the ranks at {} (this rank's address {})", r.rank,
               r.world_size, r.rendezvous, r.address);
  ranks_ = std::make_unique<LearnerRanks>(r);
  loop_.set_reducer(ranks_.get());
  exchange_ = std::make_unique<RankExchange>(*ranks_, identity_);
  exchange_->share_start(assemble_checkpoint(setup_.run_id, loop_, ingest_), loop_, ingest_);
  ingest_.set_newest_version(loop_.version());
  spdlog::info("learner rank {} of {}: joined at policy version {}", r.rank, r.world_size,
               loop_.version());
}

std::optional<std::string> Learner::agreed_end() {
  std::optional<std::string> end;
  if (lead()) {
    end = end_reason_now();
  } else if (transport::stop_requested()) {
    end = "stop signal";
  }
  if (!ranks_) return end;
  double vote = end ? 1.0 : 0.0;
  ranks_->max(&vote, 1);
  if (vote > 0 && !end) end = "another learner rank ended the run";
  return end;
}

bool Learner::agreed_batch(bool have_chunks) {
  if (!ranks_) return have_chunks;
  double vote = have_chunks ? 1.0 : 0.0;
  ranks_->max(&vote, 1);
  return vote > 0;
}

graphprox::proto::Checkpoint Learner::checkpoint() {
  graphprox::proto::Checkpoint c = assemble_checkpoint(setup_.run_id, loop_, ingest_);
  if (exchange_) exchange_->add_to(c);
  return c;
}

void Learner::publish_weights() {
  // Before the write: an actor's first chunk of the new version can arrive
  // before write() returns, and must not count as from the future.
  ingest_.set_newest_version(loop_.version());
  weights_->write(loop_.weights());
}

Status Learner::status(graphprox::proto::LearnerPhase phase) {
  Status s;
  loop_.report(s);
  ingest_.report(s);
  if (exchange_) exchange_->add_to(s, loop_, ingest_);
  roster_.report(s);
  add_transport_drops(node_->counters(), *s.mutable_dropped());
  s.set_finished(phase == graphprox::proto::finished);
  s.set_phase(phase);
  *s.mutable_learner() = identity_;
  return s;
}

void Learner::publish_status(graphprox::proto::LearnerPhase phase) {
  const Status s = status(phase);
  status_->write(s);
  run_dir_.append_metrics(s);
  spdlog::info("v{} updates {} env steps {} success {:.1f}% ({} episodes) {:.0f} samples/s",
               s.policy_version(), s.updates(), s.env_steps(), s.success_rate(), s.episodes(),
               s.samples_per_s());
}

std::optional<std::string> Learner::end_reason_now() const {
  RunProgress p;
  if (receiver_->displaced()) p.displaced_by = receiver_->displaced_by();
  p.env_steps = loop_.env_steps();
  p.window_episodes = loop_.episodes().size();
  if (options_.target_success > 0) p.success_rate = loop_.episodes().averages().success_rate;
  p.seconds = loop_.seconds_since_start();
  return end_reason({setup_.ppo.env_step_budget, options_.target_success, options_.min_episodes,
                     options_.max_wall_s},
                    p);
}

void Learner::note_waiting() {
  spdlog::info(
      "{:.0f} s without a trajectory chunk: waiting for actors (run '{}', DDS domain {}, "
      "partition {}); start graphprox-actor --config with the same run id, domain and "
      "partition",
      loop_.seconds_since_start(), setup_.run_id, setup_.transport.domain_id, node_->partition());
}

int Learner::run() {
  transport::install_stop_signals();
  node_ = std::make_unique<transport::DdsNode>(setup_.run_id, "learner", setup_.transport);
  std::optional<transport::ControlWriter> control;
  if (lead()) {
    {
      transport::StatusReader statuses = node_->reader<Status>();
      if (auto rival = find_rival(statuses, identity_, kRivalWaitS))
        refuse_rival(*rival, setup_.run_id, *node_);
    }
    // Only now, with the run known to be this learner's, is the run dir written.
    run_dir_.keep_config_copy(options_.config_path);
    run_dir_.write_dds_file(setup_.run_id, setup_.transport.domain_id, node_->partition(),
                            identity_);
    if (!init_policy_json_.empty()) run_dir_.write_init_policy(init_policy_json_);
    run_dir_.open_metrics();
  }
  if (options_.ranks.world_size > 1) join_ranks();
  if (lead()) {
    weights_ = std::make_unique<transport::WeightsWriter>(
        node_->writer<graphprox::proto::PolicyWeights>());
    status_ = std::make_unique<transport::StatusWriter>(node_->writer<Status>());
    control.emplace(node_->writer<graphprox::proto::Control>());
    publish_status(graphprox::proto::starting);
    publish_weights();
    spdlog::info("learner of run '{}' on DDS domain {}, partition {}: policy version {} published",
                 setup_.run_id, setup_.transport.domain_id, node_->partition(), loop_.version());
  }

  // Only rank 0 watches for rival learners: the other ranks publish no status.
  receiver_ = std::make_unique<ReceiveThread>(*node_, ingest_, roster_, identity_, lead());
  Clock::time_point last_status = Clock::now(), last_checkpoint = Clock::now();
  Clock::time_point last_wait_note = Clock::now();
  uint64_t checkpointed_version = loop_.version();  // a resumed run's newest checkpoint holds it
  std::string why;
  int exit_status = 0;
  try {
    for (;;) {
      if (std::optional<std::string> end = agreed_end()) {
        why = std::move(*end);
        break;
      }
      std::vector<graphprox::proto::TrajectoryChunk> chunks = loop_.next_batch(queue_);
      if (agreed_batch(!chunks.empty())) {
        // Another rank's batch is ready: this one trains on what it has.
        if (chunks.empty()) chunks = queue_.pop(loop_.batch_share(), std::chrono::milliseconds(0));
        const uint64_t before = loop_.version();
        loop_.train_on(std::move(chunks));
        // Rank 0's publish_weights() tells its ingest; the others' learn it here.
        if (!lead()) ingest_.set_newest_version(loop_.version());
        if (exchange_) exchange_->after_update(++exchanges_, loop_, ingest_);
        if (lead() && loop_.version() != before) publish_weights();
      }
      if (!lead()) continue;
      const double since_status = seconds_since(last_status);
      if (since_status >= options_.status_period_s) {
        loop_.end_status_period(since_status);
        publish_status(loop_.updates() ? graphprox::proto::training : graphprox::proto::waiting);
        last_status = Clock::now();
      }
      // A checkpoint names its version: one is written only when the version
      // moved on since the last (an equal one would overwrite it unchanged).
      if (seconds_since(last_checkpoint) >= options_.checkpoint_period_s && loop_.updates() > 0 &&
          loop_.version() != checkpointed_version) {
        store_.save(checkpoint());
        checkpointed_version = loop_.version();
        last_checkpoint = Clock::now();
      }
      if (ingest_.received() == 0 && seconds_since(last_wait_note) >= kWaitNoteS) {
        note_waiting();
        last_wait_note = Clock::now();
      }
    }
    spdlog::info("finishing: {}", why);
  } catch (const std::exception& e) {
    spdlog::error("training failed: {}", e.what());
    why = std::string("training failed: ") + e.what();
    exit_status = 1;
  }
  receiver_->stop();
  // Chunks still queued are never trained on: the queue counts them
  // (at_shutdown), so that received = trained + dropped holds in the final status.
  queue_.close();
  if (exchange_ && exit_status == 0) {
    try {
      exchange_->finish(loop_, ingest_);
    } catch (const std::exception& e) {
      spdlog::error("the ranks' final reports failed: {}", e.what());
      exit_status = 1;
    }
  }
  if (!lead()) {
    spdlog::info("learner rank {} done ({}): {} chunks received, {} trained", options_.ranks.rank,
                 why, ingest_.received(), loop_.chunks_trained());
    node_->shutdown();
    return exit_status;
  }
  if (receiver_->displaced()) {
    // The run is the older learner's: no checkpoint, no export, and no STOP
    // (which would stop its actors).
    spdlog::error("stopping without a checkpoint or a policy: {}", why);
    node_->shutdown();
    return 1;
  }

  if (loop_.updates() == 0) {
    // Nothing was trained: an untrained policy.pt would pass for a result.
    spdlog::error(
        "no policy written: not one update was made ({} chunks received; were any actors "
        "running on DDS domain {}, partition {}?)",
        ingest_.received(), setup_.transport.domain_id, node_->partition());
    exit_status = 1;
  } else {
    // A lost rank ends here too: the checkpoint keeps the updates made.
    const std::string saved = store_.save(checkpoint());
    const std::string policy = run_dir_.file("policy.pt");
    export_policy(setup_, setup_.model, loop_.network(), loop_.version(), policy);
    std::map<uint32_t, uint64_t> by_actor = ingest_.received_by_actor();
    if (exchange_) exchange_->add_to(by_actor);
    run_dir_.write_summary(
        status(graphprox::proto::finished),
        {options_.config_path, to_string(setup_.model.kind),
         exit_status == 0 ? why : "failed: " + why, setup_.floors ? 0 : setup_.robots, by_actor});
    spdlog::info("final checkpoint {}, policy {}", saved, policy);
  }
  spdlog::info("chunks received by actor: {}", ingest_.describe_received_by_actor());
  stop_actors(*control, *status_, why, [this] { publish_status(graphprox::proto::finished); });
  node_->shutdown();
  return exit_status;
}

}  // namespace

int run_learner(const LearnerOptions& options) { return Learner(options).run(); }

}  // namespace gp
