#include "learner/learner_service.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "config/run_config.h"
#include "learner/checkpoint_store.h"
#include "learner/chunk_ingest.h"
#include "learner/episode_window.h"
#include "learner/ingest_queue.h"
#include "learner/ppo_trainer.h"
#include "learner/rival_learners.h"
#include "learner/rollout_batch.h"
#include "learner/trainer_state.h"
#include "model/make_model.h"
#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "modelspec/model_proto.h"
#include "policy/export_policy.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "util/atomic_file.h"
#include "util/clock.h"
#include "util/input_error.h"
#include "util/json_reader.h"
#include "util/json_writer.h"
#include "util/machine.h"
#include "util/proto_json.h"

namespace gp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using graphprox::proto::Checkpoint;
using graphprox::proto::Status;
using graphprox::proto::TrajectoryChunk;

// An actor as its heartbeats show it.
struct ActorRecord {
  Clock::time_point seen;
  graphprox::proto::Heartbeat last;
  uint32_t restarts = 0;  // heartbeats from a new process under the same id
  bool lost = false;      // reported lost; cleared by its next heartbeat
};

// How long a starting learner listens for another learner's status before
// it publishes anything (discovery on loopback takes well under a second).
constexpr double kRivalWaitS = 1.5;
// How often a learner without data says what it waits for.
constexpr double kWaitNoteS = 5.0;

// What the receive thread and the training loop share besides the ingest.
struct Shared {
  std::mutex mutex;
  std::map<uint32_t, ActorRecord> actors;  // by actor id
  std::atomic<bool> stop{false};
  // Set when an older learner turned up on this run's partition: this one yields.
  std::atomic<bool> displaced{false};
  LearnerIdentity displaced_by;  // under mutex
};

// Statuses of other live learners on the partition: the younger of two yields.
void watch_rivals(transport::StatusReader& statuses, const LearnerIdentity& self, RivalWatch& watch,
                  std::set<uint64_t>& warned, Shared& shared) {
  for (auto& s : statuses.take_all(16, 0.0)) {
    const std::optional<LearnerIdentity> rival = watch.live_rival(s.message);
    if (!rival) continue;
    const LearnerIdentity& other = *rival;
    if (keeps_run(self, other)) {
      if (warned.insert(other.instance()).second)
        spdlog::warn("another learner ({}) joined this run's partition; it is younger and yields",
                     describe(other));
    } else if (!shared.displaced.load()) {
      std::lock_guard<std::mutex> lock(shared.mutex);
      shared.displaced_by = other;
      shared.displaced.store(true);
    }
  }
}

void receive_loop(transport::DdsNode& node, ChunkIngest& ingest, Shared& shared,
                  const LearnerIdentity& self) {
  transport::TrajectoryReader chunks = node.reader<TrajectoryChunk>();
  transport::HeartbeatReader heartbeats = node.reader<graphprox::proto::Heartbeat>();
  transport::StatusReader statuses = node.reader<Status>();
  RivalWatch watch(self);
  std::set<uint64_t> warned;  // younger rivals already logged
  while (!shared.stop.load()) {
    ingest.take_from(chunks, 64, 0.05);
    watch_rivals(statuses, self, watch, warned, shared);
    for (auto& h : heartbeats.take_all(256, 0.0)) {
      std::lock_guard<std::mutex> lock(shared.mutex);
      auto [it, first] = shared.actors.try_emplace(h.message.actor_id());
      ActorRecord& a = it->second;
      if (!first && a.last.pid() != h.message.pid()) {
        ++a.restarts;
        spdlog::info("actor {} is back as pid {} on {} ({} restarts)", h.message.actor_id(),
                     h.message.pid(), h.message.host(), a.restarts);
      } else if (first) {
        spdlog::info("actor {} joined: host {}, pid {}", h.message.actor_id(), h.message.host(),
                     h.message.pid());
      }
      if (a.lost) spdlog::info("actor {} is alive again", h.message.actor_id());
      a.lost = false;
      a.seen = Clock::now();
      a.last = std::move(h.message);
    }
  }
}

class Learner {
 public:
  explicit Learner(const LearnerOptions& o)
      : options_(o),
        setup_(load_run_config(o.config_path)),
        store_(prepare_run_dir(o.run_dir), o.keep_checkpoints),
        queue_(std::max<size_t>(4 * static_cast<size_t>(setup_.ppo.batch_chunks), 64)),
        ingest_(*setup_.map, model_fingerprint(setup_.model), setup_.robots,
                setup_.actor.chunk_steps, queue_) {
    transport::apply_environment_overrides(setup_.transport);
    torch::manual_seed(setup_.seed);
    model_ = make_model(setup_.model);
    trainer_ = std::make_unique<PpoTrainer>(model_, setup_.map, setup_.ppo, setup_.seed,
                                            setup_.model.features);
    if (!o.init_policy.empty()) {
      if (o.resume) {
        throw InputError("--init-policy", 0,
                         "starts a new run and --resume continues one; give one of them");
      }
      init_from_policy();
    }
    if (o.resume) {
      resume();
    } else if (!store_.list().empty()) {
      // A fresh run would interleave its checkpoints with the old run's.
      throw InputError(o.run_dir, 0,
                       "holds checkpoints of an earlier run; pass --resume to continue it, or "
                       "choose another --run-dir");
    }
  }

  int run();

 private:
  static std::string prepare_run_dir(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError(dir, 0, "cannot create the run dir: " + ec.message());
    return dir;
  }

  void resume();
  void init_from_policy();
  std::string init_policy_file() const {
    return (fs::path(options_.run_dir) / "init_policy.json").string();
  }
  void keep_config_copy();
  void write_dds_file();
  void write_summary(const std::string& why);
  void publish_weights();
  void train_on(std::vector<TrajectoryChunk> chunks);
  Status status(const std::string& phase);
  void publish_status(const std::string& phase);
  Checkpoint checkpoint();
  bool finished(std::string& why);

  LearnerOptions options_;
  LearnerIdentity identity_ = this_learner(options_.run_dir);
  RunSetup setup_;
  CheckpointStore store_;
  ActorCritic model_;
  std::unique_ptr<PpoTrainer> trainer_;
  std::ofstream metrics_;
  std::string init_policy_json_;  // <run dir>/init_policy.json of a run started from a policy
  std::unique_ptr<transport::DdsNode> node_;
  std::unique_ptr<transport::WeightsWriter> weights_;
  std::unique_ptr<transport::StatusWriter> status_;
  IngestQueue queue_;
  ChunkIngest ingest_;
  Shared shared_;
  EpisodeWindow episodes_;
  PpoStats last_;
  uint64_t version_ = 0, updates_ = 0, chunks_trained_ = 0;
  double wall_before_ = 0.0;  // training time of earlier runs (resume)
  Clock::time_point start_ = Clock::now();
  // Samples-per-second over the last status period, and lag over the last update.
  uint64_t samples_since_status_ = 0;
  double lag_min_ = 0, lag_mean_ = 0, lag_max_ = 0;
  double samples_per_s_ = 0;
};

void Learner::resume() {
  const auto newest = store_.newest();
  if (!newest) {
    spdlog::info("--resume: no checkpoint in {}, starting fresh", store_.dir());
    return;
  }
  const auto& [path, c] = *newest;
  if (c.run_id() != setup_.run_id) {
    throw InputError(path, 0,
                     "checkpoint of run '" + c.run_id() + "', config says '" + setup_.run_id + "'");
  }
  try {
    load_weights(c.weights(), setup_.model, *model_);
    restore_trainer_state(c, *trainer_);
  } catch (const WeightsError& e) {
    throw InputError(path, 0, std::string("does not fit the config's model: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, std::string("does not fit the config's trainer: ") + e.what());
  }
  version_ = c.policy_version();
  updates_ = c.updates();
  chunks_trained_ = c.chunks_trained();
  ingest_.restore(c.chunks_received(), {c.dropped().begin(), c.dropped().end()});
  wall_before_ = c.wall_s();
  episodes_.restore(c.recent_episodes(), c.episodes());
  spdlog::info("resumed from {}: version {}, {} env steps", path, version_, c.env_steps());
}

void Learner::init_from_policy() {
  const std::string& path = options_.init_policy;
  const PolicyFile file = load_policy_file(path);
  try {
    load_network_weights(file.weights, setup_.model, *model_);
  } catch (const WeightsError& e) {
    throw InputError(path, 0, std::string("does not fit the config's network: ") + e.what());
  }
  // What the run started from, kept in the run dir so summary.json names it
  // after any number of resumed legs: the policy's version and, when a
  // packaged summary.json sits beside it, the training that made it.
  double env_steps = 0.0, wall_s = 0.0;
  const fs::path summary = fs::path(path).parent_path() / "summary.json";
  if (fs::exists(summary)) {
    const Json s = read_json_file(summary.string());
    try {
      env_steps = s["env_steps"].number;
      wall_s = s["wall_s"].number;
    } catch (const JsonError& e) {
      throw InputError(summary.string(), 0, e.what());
    }
  }
  JsonWriter w;
  w.begin_object();
  w.key("path").value(path);
  w.key("version").value(static_cast<unsigned long long>(file.weights.version()));
  w.key("env_steps").value(env_steps);
  w.key("wall_s").value(wall_s);
  w.end_object();
  init_policy_json_ = w.str() + "\n";  // written once the run is known to be this learner's
  spdlog::info("initial weights from {} (version {})", path, file.weights.version());
}

// The run dir keeps the config of its latest start; a resumed run's earlier
// config is kept as config.textproto.previous when it differs.
void Learner::keep_config_copy() {
  const fs::path copy = fs::path(options_.run_dir) / "config.textproto";
  const std::string text = read_file(options_.config_path);
  if (fs::exists(copy)) {
    const std::string before = read_file(copy.string());
    if (before == text) return;
    write_file_atomically(copy.string() + ".previous", before);
  }
  write_file_atomically(copy.string(), text);
}

// <run dir>/dds.json: where the run is on DDS, so that `graphprox monitor
// --run-dir` finds it whatever partition and domain it was given.
void Learner::write_dds_file() {
  JsonWriter w;
  w.begin_object();
  w.key("run_id").value(setup_.run_id);
  w.key("domain_id").value(static_cast<unsigned long long>(setup_.transport.domain_id));
  w.key("partition").value(node_->partition());
  w.key("learner_host").value(identity_.host());
  w.key("learner_pid").value(static_cast<unsigned long long>(identity_.pid()));
  w.end_object();
  write_file_atomically((fs::path(options_.run_dir) / "dds.json").string(), w.str() + "\n");
}

// <run dir>/summary.json: what the run trained and where, for `graphprox
// package` and the results page.
void Learner::write_summary(const std::string& why) {
  const Status s = status("finished");
  JsonWriter w;
  w.begin_object();
  w.key("run_id").value(setup_.run_id);
  w.key("config").value(options_.config_path);
  w.key("model").value(to_string(setup_.model.kind));
  w.key("end").value(why);
  w.key("policy_version").value(static_cast<unsigned long long>(version_));
  w.key("updates").value(static_cast<unsigned long long>(updates_));
  w.key("env_steps").value(static_cast<unsigned long long>(trainer_->env_steps()));
  w.key("robot_transitions")
      .value(static_cast<unsigned long long>(trainer_->env_steps() * setup_.robots));
  w.key("wall_s").value(s.wall_s());
  w.key("episodes").value(static_cast<unsigned long long>(s.episodes()));
  w.key("rolling_success_rate").value(s.success_rate());
  w.key("rolling_all_success_rate").value(s.all_success_rate());
  w.key("chunks_trained").value(static_cast<unsigned long long>(chunks_trained_));
  w.key("chunks_received").value(static_cast<unsigned long long>(s.chunks_received()));
  // Per actor id, since this learner process started.
  w.key("chunks_received_by_actor").begin_object();
  for (const auto& [actor, n] : ingest_.received_by_actor())
    w.key(std::to_string(actor)).value(static_cast<unsigned long long>(n));
  w.end_object();
  if (fs::exists(init_policy_file())) {
    try {
      const Json p = read_json_file(init_policy_file());
      const std::string path = p["path"].string;
      const double version = p["version"].number, steps = p["env_steps"].number,
                   wall = p["wall_s"].number;
      w.key("init_policy").begin_object();
      w.key("path").value(path);
      w.key("version").value(version);
      w.key("env_steps").value(steps);
      w.key("wall_s").value(wall);
      w.end_object();
    } catch (const std::runtime_error& e) {  // InputError or JsonError
      spdlog::error("summary.json: leaving out init_policy: {}", e.what());
    }
  }
  w.key("finished_utc").value(utc_timestamp());
  w.key("machine").value(machine_description());
  w.end_object();
  write_file_atomically((fs::path(options_.run_dir) / "summary.json").string(), w.str() + "\n");
}

Checkpoint Learner::checkpoint() {
  Checkpoint c;
  c.set_run_id(setup_.run_id);
  c.set_policy_version(version_);
  *c.mutable_weights() = to_weights(*model_, setup_.model, version_);
  save_trainer_state(*trainer_, c);
  c.set_updates(updates_);
  c.set_chunks_trained(chunks_trained_);
  c.set_chunks_received(ingest_.received());
  for (const auto& [k, v] : ingest_.dropped()) (*c.mutable_dropped())[k] = v;
  c.set_wall_s(wall_before_ + seconds_since(start_));
  c.set_episodes(episodes_.total());
  for (const auto& e : episodes_.recent()) *c.add_recent_episodes() = e;
  return c;
}

void Learner::publish_weights() {
  weights_->write(to_weights(*model_, setup_.model, version_));
  ingest_.set_newest_version(version_);
}

void Learner::train_on(std::vector<TrajectoryChunk> chunks) {
  RolloutBatch batch(setup_.robots);
  double lag_sum = 0;
  lag_min_ = 1e18;
  lag_max_ = 0;
  int kept = 0;
  for (const TrajectoryChunk& c : chunks) {
    const uint64_t lag = version_ - std::min(version_, c.policy_version());
    if (lag > static_cast<uint64_t>(setup_.ppo.max_policy_lag)) {
      ingest_.drop("stale");
      continue;
    }
    lag_sum += static_cast<double>(lag);
    lag_min_ = std::min(lag_min_, static_cast<double>(lag));
    lag_max_ = std::max(lag_max_, static_cast<double>(lag));
    batch.add(c);
    ++kept;
    for (const auto& end : c.episode_ends()) episodes_.add(end.metrics());
  }
  if (kept == 0) {
    lag_min_ = lag_max_ = 0;
    return;
  }
  lag_mean_ = lag_sum / kept;
  last_ = trainer_->update(batch);
  chunks_trained_ += static_cast<uint64_t>(kept);
  samples_since_status_ += static_cast<uint64_t>(last_.samples);
  ++updates_;
  ++version_;
  publish_weights();
}

Status Learner::status(const std::string& phase) {
  Status s;
  s.set_run_id(setup_.run_id);
  s.set_policy_version(version_);
  s.set_updates(updates_);
  s.set_env_steps(trainer_->env_steps());
  s.set_chunks_trained(chunks_trained_);
  s.set_chunks_received(ingest_.received());
  for (const auto& [k, v] : ingest_.dropped()) (*s.mutable_dropped())[k] = v;
  {
    std::lock_guard<std::mutex> lock(shared_.mutex);
    uint32_t alive = 0, lost = 0;
    uint64_t restarts = 0;
    for (auto& [id, a] : shared_.actors) {
      const double silent = seconds_since(a.seen);
      if (silent >= options_.actor_timeout_s && !a.lost) {
        a.lost = true;
        spdlog::warn("actor {} (pid {} on {}) lost: no heartbeat for {:.1f} s", id, a.last.pid(),
                     a.last.host(), silent);
      }
      graphprox::proto::ActorState* out = s.add_actors();
      out->set_actor_id(id);
      out->set_host(a.last.host());
      out->set_pid(a.last.pid());
      out->set_alive(silent < options_.actor_timeout_s);
      out->set_silent_s(silent);
      out->set_policy_version(a.last.policy_version());
      out->set_state(out->alive() ? a.last.state() : "lost");
      out->set_restarts(a.restarts);
      out->set_env_steps_per_s(a.last.env_steps_per_s());
      out->set_chunks_sent(a.last.chunks_sent());
      ++(out->alive() ? alive : lost);
      restarts += a.restarts;
    }
    s.set_actors_alive(alive);
    s.set_actors_lost(lost);
    s.set_actor_restarts(restarts);
  }
  for (const auto& [k, v] : node_->counters())
    if (k != "accepted" && v) (*s.mutable_dropped())["transport_" + k] = v;
  s.set_samples_per_s(samples_per_s_);
  s.set_lag_min(lag_min_);
  s.set_lag_mean(lag_mean_);
  s.set_lag_max(lag_max_);
  s.set_policy_loss(last_.policy_loss);
  s.set_value_loss(last_.value_loss);
  s.set_entropy(last_.entropy);
  s.set_approx_kl(last_.approx_kl);
  s.set_clip_fraction(last_.clip_fraction);
  s.set_explained_variance(last_.explained_variance);
  s.set_grad_norm(last_.grad_norm);
  s.set_learning_rate(trainer_->learning_rate());
  const EpisodeAverages e = episodes_.averages();
  s.set_success_rate(e.success_rate);
  s.set_all_success_rate(e.all_success_rate);
  s.set_makespan(e.makespan);
  s.set_collisions(e.collisions);
  s.set_avg_path_length(e.avg_path_length);
  s.set_episode_return(e.episode_return);
  s.set_episodes(episodes_.total());
  s.set_wall_s(wall_before_ + seconds_since(start_));
  s.set_env_step_budget(setup_.ppo.env_step_budget);
  s.set_finished(phase == "finished");
  s.set_phase(phase);
  *s.mutable_learner() = identity_;
  return s;
}

void Learner::publish_status(const std::string& phase) {
  const Status s = status(phase);
  status_->write(s);
  metrics_ << proto_to_json_line(s) << "\n";
  metrics_.flush();
  spdlog::info("v{} updates {} env steps {} success {:.1f}% ({} episodes) {:.0f} samples/s",
               s.policy_version(), s.updates(), s.env_steps(), s.success_rate(), s.episodes(),
               s.samples_per_s());
}

bool Learner::finished(std::string& why) {
  if (shared_.displaced.load()) {
    std::lock_guard<std::mutex> lock(shared_.mutex);
    why = "another, older learner trains this run (" + describe(shared_.displaced_by) + ")";
    return true;
  }
  if (transport::stop_requested()) {
    why = "signal " + std::to_string(transport::stop_signal());
    return true;
  }
  const uint64_t budget = setup_.ppo.env_step_budget;
  if (budget && trainer_->env_steps() >= budget) {
    why = "env-step budget reached";
    return true;
  }
  if (options_.target_success > 0 && episodes_.size() >= options_.min_episodes &&
      episodes_.averages().success_rate >= options_.target_success) {
    why = "target success reached";
    return true;
  }
  if (options_.max_wall_s > 0 && seconds_since(start_) >= options_.max_wall_s) {
    why = "wall-time limit reached";
    return true;
  }
  return false;
}

int Learner::run() {
  transport::install_stop_signals();
  node_ = std::make_unique<transport::DdsNode>(setup_.run_id, "learner", setup_.transport);
  {
    transport::StatusReader statuses = node_->reader<Status>();
    if (auto rival = find_rival(statuses, identity_, kRivalWaitS))
      refuse_rival(*rival, setup_.run_id, *node_);
  }
  // Only now, with the run known to be this learner's, is the run dir written.
  keep_config_copy();
  write_dds_file();
  if (!init_policy_json_.empty()) write_file_atomically(init_policy_file(), init_policy_json_);
  metrics_.open((fs::path(options_.run_dir) / "metrics.jsonl").string(), std::ios::app);
  if (!metrics_) throw InputError(options_.run_dir, 0, "cannot write metrics.jsonl in the run dir");
  weights_ =
      std::make_unique<transport::WeightsWriter>(node_->writer<graphprox::proto::PolicyWeights>());
  status_ = std::make_unique<transport::StatusWriter>(node_->writer<Status>());
  transport::ControlWriter control = node_->writer<graphprox::proto::Control>();
  publish_status("starting");
  publish_weights();
  spdlog::info("learner of run '{}' on DDS domain {}, partition {}: policy version {} published",
               setup_.run_id, setup_.transport.domain_id, node_->partition(), version_);

  const size_t batch = static_cast<size_t>(setup_.ppo.batch_chunks);
  std::thread receiver([&] { receive_loop(*node_, ingest_, shared_, identity_); });

  Clock::time_point last_status = Clock::now(), last_checkpoint = Clock::now();
  Clock::time_point last_wait_note = Clock::now();
  uint64_t checkpointed_version = version_;  // a resumed run's newest checkpoint holds it
  std::string why;
  int exit_status = 0;
  try {
    while (!finished(why)) {
      std::vector<TrajectoryChunk> chunks = queue_.pop(batch, std::chrono::milliseconds(100));
      // Fewer chunks than a batch and none arriving: every actor is waiting
      // for this update (actor.collects_per_version), so train on what is here.
      if (chunks.empty() && queue_.size() > 0 && seconds_since(queue_.last_push()) > 0.5)
        chunks = queue_.pop(queue_.size(), std::chrono::milliseconds(0));
      if (!chunks.empty()) train_on(std::move(chunks));
      const double since_status = seconds_since(last_status);
      if (since_status >= options_.status_period_s) {
        samples_per_s_ = static_cast<double>(samples_since_status_) / since_status;
        samples_since_status_ = 0;
        publish_status(updates_ ? "training" : "waiting");
        last_status = Clock::now();
      }
      // A checkpoint names its version: one is written only when the version
      // moved on since the last (an equal one would overwrite it unchanged).
      if (seconds_since(last_checkpoint) >= options_.checkpoint_period_s && updates_ > 0 &&
          version_ != checkpointed_version) {
        store_.save(checkpoint());
        checkpointed_version = version_;
        last_checkpoint = Clock::now();
      }
      if (ingest_.received() == 0 && seconds_since(last_wait_note) >= kWaitNoteS) {
        spdlog::info(
            "{:.0f} s without a trajectory chunk: waiting for actors (run '{}', DDS domain {}, "
            "partition {}); start graphprox-actor --config with the same run id, domain and "
            "partition",
            seconds_since(start_), setup_.run_id, setup_.transport.domain_id, node_->partition());
        last_wait_note = Clock::now();
      }
    }
    spdlog::info("finishing: {}", why);
  } catch (const std::exception& e) {
    spdlog::error("training failed: {}", e.what());
    exit_status = 1;
  }
  shared_.stop.store(true);
  receiver.join();
  // Chunks still queued are never trained on: counted, so that received =
  // trained + dropped holds in the final status.
  const size_t left = queue_.size();
  if (left) ingest_.drop("at_shutdown", left);
  queue_.close();
  if (shared_.displaced.load()) {
    // The run is the older learner's: no checkpoint, no export, and no STOP
    // (which would stop its actors).
    spdlog::error("stopping without a checkpoint or a policy: {}", why);
    node_->shutdown();
    return 1;
  }

  if (updates_ == 0) {
    // Nothing was trained: an untrained policy.pt would pass for a result.
    spdlog::error(
        "no policy written: not one update was made ({} chunks received; were any actors "
        "running on DDS domain {}, partition {}?)",
        ingest_.received(), setup_.transport.domain_id, node_->partition());
    exit_status = 1;
  } else {
    const std::string saved = store_.save(checkpoint());
    const std::string policy = (fs::path(options_.run_dir) / "policy.pt").string();
    export_policy(setup_, setup_.model, *model_, version_, policy);
    write_summary(exit_status == 0 ? why : "failed");
    spdlog::info("final checkpoint {}, policy {}", saved, policy);
  }
  std::string by_actor;
  for (const auto& [actor, n] : ingest_.received_by_actor())
    by_actor += (by_actor.empty() ? "" : ", ") + std::to_string(actor) + ": " + std::to_string(n);
  spdlog::info("chunks received by actor: {}", by_actor.empty() ? "none" : by_actor);
  graphprox::proto::Control stop;
  stop.set_command(graphprox::proto::Control::COMMAND_STOP);
  stop.set_reason(why);
  control.write(stop);
  publish_status("finished");
  control.wait_for_acks(2.0);
  status_->wait_for_acks(2.0);
  node_->shutdown();
  return exit_status;
}

}  // namespace

int run_learner(const LearnerOptions& options) { return Learner(options).run(); }

}  // namespace gp
