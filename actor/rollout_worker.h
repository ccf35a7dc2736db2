#pragma once
// The actor's core: a shard of K simulators stepped together by one policy.
// Every collect() runs T steps of all K environments - featurise, batched
// inference without gradients, actions sampled from the masked softmax with
// a seeded generator, one simulator step - and returns trajectory chunks in
// the compact state form of proto TrajectoryChunk: states, actions,
// behaviour log-probabilities and values, rewards, episode ends with the
// final state (for the learner's bootstrap) and the episode's metrics.
// Environments keep running across chunks; an episode that ends is reset at
// once.
//
// On the run's map (the default) every collect returns K chunks of T steps,
// one per environment, and an episode may end inside a chunk (the next state
// is then already the new episode's first). With training floors
// (RolloutOptions::floors) each episode draws its own floor and robot count
// (floors/episode_floors.h), so a chunk ends with its episode: a collect
// then returns one or more chunks per environment, each of at most T steps
// on one floor, and a chunk carries its floor (TrajectoryChunk.floor).
// Environments on the same floor share one batched inference.
//
// Imitation (RolloutOptions::imitation): every environment runs the expert
// (PIBT) beside the simulator and every chunk carries its action for each
// robot and state (expert_actions). With imitation.expert pp, one-shot
// episodes are labelled by a prioritised plan from the state instead (kept
// while the robots follow it, made again every few steps when one does not,
// the states between unlabelled; expert_planned marks the plan's labels);
// lifelong ones by PIBT. An episode is driven by the expert instead of the
// policy with probability imitation.expert_episodes (DAgger's beta); its
// log-probabilities are then the policy's of the expert's action.
//
// Policies: set_policy() may be called from any thread; the new weights are
// taken at the start of the next collect(), so every chunk is produced by one
// policy and labelled with its version. The model is used read-only (never
// switched to eval mode), so the learner may share it in-process.
//
// Process set-up that mattered for speed here (measured in DISABLED_Bench):
// torch::set_num_threads(1), and glibc mallopt(M_MMAP_THRESHOLD, 32 MB) with
// mallopt(M_TRIM_THRESHOLD, 256 MB) - without the trim threshold the rollout
// on the 40x40 warehouse ran 12x slower (page faults on every tensor).
#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "config.pb.h"
#include "config/run_config.h"
#include "features/featuriser.h"
#include "floors/episode_floors.h"
#include "model/actor_critic.h"
#include "planners/pibt.h"
#include "sim/warehouse_sim.h"
#include "wire.pb.h"

namespace gp {

struct RolloutOptions {
  uint32_t actor_id = 0;
  int num_envs = 8;         // K
  int chunk_steps = 64;     // T
  uint64_t seed = 0;        // drives the simulators and the action sampler
  FeatureSpec features;     // must match the learner's
  uint64_t model_hash = 0;  // stamped on every chunk (TrajectoryChunk.model_hash)
  ImitationConfig imitation;
  std::optional<TrainingFloorsConfig> floors;  // a new floor per episode
};

class RolloutWorker {
 public:
  // Throws std::invalid_argument for num_envs or chunk_steps below 1.
  // With options.floors, `map` and `tasks` are not used.
  RolloutWorker(std::shared_ptr<const GridMap> map, SimConfig sim,
                std::unique_ptr<TaskSource> tasks, RolloutOptions options);
  // Actor `actor_id` of a run: K and T from setup.actor, imitation and floors
  // from the setup, tasks and seeds derived from setup.seed and the actor id
  // (actors never share tasks).
  RolloutWorker(const RunSetup& setup, uint32_t actor_id, FeatureSpec features = {});
  ~RolloutWorker();

  void set_policy(ActorCritic model, uint64_t version);
  bool has_policy() const;
  // The version the next collect() will use (0 before any policy).
  uint64_t policy_version() const;

  // T steps of every environment; throws std::logic_error without a policy.
  // The chunks stay valid until the next call.
  const std::vector<graphprox::proto::TrajectoryChunk>& collect();
  // Called after every step of collect(), on its thread: the actor's
  // heartbeat, since a collect can outlast the learner's actor timeout
  // (planned labels, many robots).
  void set_step_hook(std::function<void()> hook) { step_hook_ = std::move(hook); }

  int num_envs() const { return static_cast<int>(envs_.size()); }
  const WarehouseSim& env(int k) const;
  const RolloutOptions& options() const { return options_; }
  uint64_t env_steps() const { return env_steps_; }  // summed over environments
  uint64_t episodes_finished() const { return episodes_; }
  // imitation.expert pp: plans tried, and those that found none (their
  // states kept PIBT's labels).
  uint64_t plans_tried() const { return plans_; }
  uint64_t plans_failed() const { return plans_failed_; }
  // imitation.expert pp (label_from_plan).
  static constexpr int kReplanPeriod = 8;
  static constexpr int kPlanAttempts = 16;
  static constexpr double kPlanTimeLimitS = 1.0;
  static constexpr int kPlanRetrySteps = 8;
  // Training floors: the curriculum's current density bound; 0 without floors.
  double density_bound() const;

 private:
  struct Env;
  struct Group;

  void take_pending_policy();
  void reset_env(int k);
  void open_chunk(int k, int t);
  void close_chunk(int k, int steps);
  void record_state(int k, int t);
  // The PIBT expert runs with imitation labels or with features.pibt_priority.
  bool expert_runs() const {
    return options_.imitation.enabled() || options_.features.pibt_priority;
  }
  // Environment k's priorities for its current state: the simulator's, or
  // with features.pibt_priority its expert's, brought up to this state (once:
  // until label_expert plans it, calling again changes nothing).
  const float* priorities(int k);
  // Plans the expert's step for the current state; its actions are the
  // labels with imitation.
  void label_expert(int k);
  // imitation.expert pp: the labels of robots not done become the next moves
  // of a prioritised plan (planners/prioritized.h) from this state, kept
  // while every robot follows it. Once a robot leaves it, the states have no
  // label (kNoLabel) until a new plan is made, kReplanPeriod steps after the
  // last. Where no plan is found within kPlanAttempts attempts or
  // kPlanTimeLimitS, PIBT's labels stay and no plan is tried for
  // kPlanRetrySteps steps.
  void label_from_plan(int k);
  void infer();
  void record_step(int k, int t);
  void regroup();

  RolloutOptions options_;
  SimConfig sim_config_;
  std::shared_ptr<const GridMap> run_map_;
  std::shared_ptr<Featuriser> run_featuriser_;
  std::unique_ptr<TaskSource> run_tasks_;  // shared by every environment on the run's map
  std::optional<EpisodeFloors> floors_;
  std::vector<std::unique_ptr<Env>> envs_;
  std::vector<Group> groups_;  // environments that share a floor, for batched inference
  bool regroup_ = true;
  at::Generator generator_;
  uint64_t next_episode_ = 0;

  mutable std::mutex pending_mutex_;
  ActorCritic pending_model_;
  uint64_t pending_version_ = 0;
  ActorCritic model_;
  uint64_t version_ = 0;

  std::vector<graphprox::proto::TrajectoryChunk> chunks_;
  std::function<void()> step_hook_;
  size_t used_ = 0;  // chunks_ filled by this collect
  uint64_t env_steps_ = 0;
  uint64_t episodes_ = 0;
  uint64_t plans_ = 0, plans_failed_ = 0;
};

}  // namespace gp
