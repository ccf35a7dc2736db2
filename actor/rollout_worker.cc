#include "actor/rollout_worker.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

#include "features/hold_limits.h"
#include "floors/floor_message.h"
#include "modelspec/model_proto.h"
#include "planners/plan.h"
#include "planners/prioritized.h"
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
  o.imitation = setup.imitation;
  o.floors = setup.floors;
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
  out->set_walled_off(static_cast<uint32_t>(m.walled_off));
  out->set_mean_return(m.robots ? return_sum / m.robots : 0.0);
}

}  // namespace

struct RolloutWorker::Env {
  std::shared_ptr<const GridMap> map;
  std::shared_ptr<Featuriser> featuriser;
  std::unique_ptr<WarehouseSim> sim;
  std::unique_ptr<TaskSource> tasks;  // training floors: this floor's random tasks
  std::unique_ptr<PibtStepper> expert;
  Task task;
  int n = 0;
  bool expert_drives = false;
  bool lifelong = false;  // training floors: this episode has lifelong goals
  double ret = 0.0;       // this episode's return, summed over robots
  int chunk = -1;         // the open chunk in chunks_, or -1
  int t0 = 0;             // the collect step the open chunk started at
  std::vector<uint8_t> actions, expert_actions;
  std::vector<uint8_t> expert_planned;  // imitation.expert pp: the label is the plan's
  std::vector<int32_t> expert_next;
  // imitation.expert pp: the plan the labels follow, from episode step
  // plan_t (-1: none); no new plan is tried before step retry_t.
  Plan plan;
  int plan_t = -1, retry_t = 0;
  bool plan_failed = false;  // the last plan tried found none
  std::vector<float> log_probs, values, ties;
};

// Environments on one floor with one robot count: one batched inference.
struct RolloutWorker::Group {
  Featuriser* featuriser = nullptr;
  int n = 0;
  std::vector<int> envs;
  std::vector<SceneView> views;
  FeatureBatch batch;
  torch::Tensor sampled;  // int64 [envs * N, 1], reused by multinomial_out
};

RolloutWorker::RolloutWorker(std::shared_ptr<const GridMap> map, SimConfig sim,
                             std::unique_ptr<TaskSource> tasks, RolloutOptions options)
    : options_(std::move(options)),
      sim_config_(sim),
      run_map_(std::move(map)),
      generator_(at::detail::createCPUGenerator(derive_seed(options_.seed, 2))) {
  if (options_.num_envs < 1 || options_.chunk_steps < 1) {
    throw std::invalid_argument("RolloutWorker: num_envs and chunk_steps must be at least 1, got " +
                                std::to_string(options_.num_envs) + " and " +
                                std::to_string(options_.chunk_steps));
  }
  const uint64_t sim_seed = derive_seed(options_.seed, 1);
  if (options_.floors) {
    floors_.emplace(*options_.floors, derive_seed(sim_seed, 1u << 20));
  } else {
    run_tasks_ = std::move(tasks);
    run_featuriser_ = std::make_shared<Featuriser>(run_map_, options_.features);
  }
  for (int k = 0; k < options_.num_envs; ++k) {
    auto env = std::make_unique<Env>();
    if (!floors_) {
      env->map = run_map_;
      env->featuriser = run_featuriser_;
      env->n = run_tasks_->num_robots();
      // As VecSim seeds its environments, so a shard replays the same way.
      env->sim = std::make_unique<WarehouseSim>(run_map_, sim_config_, env->n,
                                                derive_seed(sim_seed, static_cast<uint64_t>(k)));
    }
    envs_.push_back(std::move(env));
  }
  for (int k = 0; k < num_envs(); ++k) reset_env(k);
}

RolloutWorker::RolloutWorker(const RunSetup& setup, uint32_t actor_id, FeatureSpec features)
    : RolloutWorker(setup.map, setup.sim,
                    setup.floors
                        ? nullptr
                        : setup.make_tasks(derive_seed(derive_seed(setup.seed, actor_id), 0)),
                    options_for(setup, actor_id, features)) {}

RolloutWorker::~RolloutWorker() = default;

const WarehouseSim& RolloutWorker::env(int k) const { return *envs_.at(k)->sim; }

double RolloutWorker::density_bound() const { return floors_ ? floors_->density_bound() : 0.0; }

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
  Env& e = *envs_[static_cast<size_t>(k)];
  for (int attempt = 0; attempt < kMaxTrivialResets; ++attempt) {
    const uint64_t episode = next_episode_++;
    if (floors_) {
      const EpisodeFloor floor = floors_->draw();
      e.map = floor.map;
      e.featuriser = std::make_shared<Featuriser>(floor.map, options_.features);
      e.n = floor.robots;
      SimConfig sim = sim_config_;
      if (floor.lifelong) {
        sim.lifelong_goals = true;
        sim.lifelong_tasks = floor.goals;
      }
      e.lifelong = floor.lifelong;
      e.sim = std::make_unique<WarehouseSim>(floor.map, sim, e.n, derive_seed(floor.seed, 2));
      e.tasks = std::make_unique<RandomTaskSource>(floor.map, e.n, derive_seed(floor.seed, 3));
      e.tasks->make(0, e.task);
      e.expert.reset();
      regroup_ = true;
    } else {
      run_tasks_->make(episode, e.task);
    }
    e.sim->reset(e.task, episode);
    if (e.sim->over()) continue;
    e.ret = 0.0;
    const size_t n = static_cast<size_t>(e.n);
    e.actions.assign(n, 0);
    e.log_probs.assign(n, 0.0f);
    e.values.assign(n, 0.0f);
    if (expert_runs()) {
      if (!e.expert) {
        e.expert = std::make_unique<PibtStepper>(e.map, e.n);
        e.expert->set_hold_limits(hold_limits(options_.features));
      }
      // The simulator's tie-breakers, so the priorities the policy reads are the expert's.
      e.ties.resize(n);
      for (int i = 0; i < e.n; ++i) e.ties[static_cast<size_t>(i)] = e.sim->tie(i);
      e.expert->reset(e.sim->goals(), derive_seed(options_.seed, (1ull << 40) + episode),
                      e.ties.data());
      e.expert_actions.assign(n, 0);
      e.expert_planned.assign(n, 0);
      e.expert_next.assign(n, 0);
      e.plan_t = -1;
      e.retry_t = 0;
      e.plan_failed = false;
    }
    if (options_.imitation.enabled()) {
      Rng coin(derive_seed(options_.seed, (1ull << 41) + episode));
      e.expert_drives = coin.uniform() < options_.imitation.expert_episodes;
    }
    return;
  }
  throw std::runtime_error("RolloutWorker: every task is over at its start (robots on goals)");
}

void RolloutWorker::open_chunk(int k, int t) {
  Env& e = *envs_[static_cast<size_t>(k)];
  const int t_steps = options_.chunk_steps - t;
  const int states = (t_steps + 1) * e.n, steps = t_steps * e.n;
  // chunks_ is a pool: a chunk's repeated fields keep their storage across collects.
  if (used_ == chunks_.size()) chunks_.emplace_back();
  e.chunk = static_cast<int>(used_++);
  e.t0 = t;
  pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(e.chunk)];
  c.Clear();
  c.set_actor_id(options_.actor_id);
  c.set_env_id(static_cast<uint32_t>(k));
  c.set_policy_version(version_);
  c.set_map_hash(e.map->fingerprint());
  c.set_model_hash(options_.model_hash);
  c.set_num_robots(static_cast<uint32_t>(e.n));
  c.set_steps(static_cast<uint32_t>(t_steps));
  c.set_first_episode_step(static_cast<uint32_t>(e.sim->t()));
  if (floors_) write_floor(*e.map, c.mutable_floor());
  c.mutable_positions()->Resize(states, 0);
  c.mutable_goals()->Resize(states, 0);
  c.mutable_done()->assign(static_cast<size_t>(states), '\0');
  c.mutable_actions()->assign(static_cast<size_t>(steps), '\0');
  c.mutable_log_probs()->Resize(steps, 0.0f);
  c.mutable_values()->Resize(steps, 0.0f);
  c.mutable_rewards()->Resize(steps, 0.0f);
  if (options_.imitation.enabled())
    c.mutable_expert_actions()->assign(static_cast<size_t>(steps), '\0');
  if (options_.imitation.expert == Expert::kPp)
    c.mutable_expert_planned()->assign(static_cast<size_t>(steps), '\0');
  if (options_.features.priority) c.mutable_priority()->Resize(states, 0.0f);
  if (options_.features.hold_unsafe_goals)
    c.mutable_held()->assign(static_cast<size_t>(states), '\0');
}

const float* RolloutWorker::priorities(int k) {
  Env& e = *envs_[static_cast<size_t>(k)];
  if (!options_.features.pibt_priority) return e.sim->priority();
  e.expert->update_priorities(e.sim->positions(), e.sim->goals(), e.sim->done());
  return e.expert->priorities();
}

void RolloutWorker::record_state(int k, int t) {
  const Env& e = *envs_[static_cast<size_t>(k)];
  pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(e.chunk)];
  const int row = (t - e.t0) * e.n;
  copy_into(c.mutable_positions(), row, e.sim->positions(), e.n);
  copy_into(c.mutable_goals(), row, e.sim->goals(), e.n);
  std::copy(e.sim->done(), e.sim->done() + e.n, c.mutable_done()->begin() + row);
  if (options_.features.priority) copy_into(c.mutable_priority(), row, priorities(k), e.n);
  if (options_.features.hold_unsafe_goals) {  // priorities(k) brought the flags up to this state
    const uint8_t* held = e.expert->held();
    std::copy(held, held + e.n, c.mutable_held()->begin() + row);
  }
}

// Truncates the open chunk of environment k to `steps` steps; its state
// `steps` was recorded by the caller.
void RolloutWorker::close_chunk(int k, int steps) {
  Env& e = *envs_[static_cast<size_t>(k)];
  pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(e.chunk)];
  const int states = (steps + 1) * e.n, acts = steps * e.n;
  c.set_steps(static_cast<uint32_t>(steps));
  c.mutable_positions()->Truncate(states);
  c.mutable_goals()->Truncate(states);
  c.mutable_done()->resize(static_cast<size_t>(states));
  c.mutable_actions()->resize(static_cast<size_t>(acts));
  c.mutable_log_probs()->Truncate(acts);
  c.mutable_values()->Truncate(acts);
  c.mutable_rewards()->Truncate(acts);
  if (options_.imitation.enabled()) c.mutable_expert_actions()->resize(static_cast<size_t>(acts));
  if (options_.imitation.expert == Expert::kPp)
    c.mutable_expert_planned()->resize(static_cast<size_t>(acts));
  if (options_.features.priority) c.mutable_priority()->Truncate(states);
  if (options_.features.hold_unsafe_goals) c.mutable_held()->resize(static_cast<size_t>(states));
  e.chunk = -1;
}

void RolloutWorker::label_expert(int k) {
  Env& e = *envs_[static_cast<size_t>(k)];
  const WarehouseSim& sim = *e.sim;
  e.expert->step(sim.positions(), sim.goals(), sim.done(), e.expert_next.data());
  // The flags of the state the policy sees (step() leaves them as they were).
  const uint8_t* held = options_.features.hold_unsafe_goals ? e.expert->held() : nullptr;
  for (int i = 0; i < e.n; ++i) {
    uint8_t a =
        sim.done()[i]
            ? static_cast<uint8_t>(kWait)
            : static_cast<uint8_t>(action_between(*e.map, sim.positions()[i], e.expert_next[i]));
    // PIBT may still let a held robot arrive when robots arriving in the same
    // step make its goal safe; the policy's mask forbids that move, so the
    // label is to wait, as PIBT does while the goal stays unsafe.
    if (held && held[i] && a != kWait && e.expert_next[i] == sim.goals()[i]) a = kWait;
    e.expert_actions[static_cast<size_t>(i)] = a;
  }
  if (options_.imitation.expert != Expert::kPp) return;
  std::fill(e.expert_planned.begin(), e.expert_planned.end(), 0);
  if (!sim.config().lifelong_goals) label_from_plan(k);
}

void RolloutWorker::label_from_plan(int k) {
  Env& e = *envs_[static_cast<size_t>(k)];
  const WarehouseSim& sim = *e.sim;
  const int t = sim.t();
  const auto plan_holds = [&] {
    if (e.plan_t < 0) return false;
    for (int i = 0; i < e.n; ++i)
      if (e.plan.at(i, t - e.plan_t) != sim.positions()[i]) return false;
    return true;
  };
  if (!plan_holds()) {
    // A plan the policy left: no labels until the next is due (planning
    // every state would cost the actor most of its rate). Where none was
    // found: PIBT's.
    if (e.plan_t >= 0) e.retry_t = e.plan_t + kReplanPeriod;
    e.plan_t = -1;
    if (t < e.retry_t) {
      if (!e.plan_failed)
        for (int i = 0; i < e.n; ++i)
          if (!sim.done()[i]) e.expert_actions[static_cast<size_t>(i)] = kNoLabel;
      return;
    }
    Task task;
    task.starts.assign(sim.positions(), sim.positions() + e.n);
    task.goals.assign(sim.goals(), sim.goals() + e.n);
    PlannerLimits limits;
    limits.time_limit_s = kPlanTimeLimitS;
    limits.max_steps = std::max(1, sim.config().max_steps - t);
    PrioritizedPlanner pp(derive_seed(options_.seed, (1ull << 42) + plans_++), kPlanAttempts);
    PlanResult r = pp.solve(e.map, task, limits);
    e.plan_failed = !r.solved;
    if (!r.solved) {
      ++plans_failed_;
      e.retry_t = t + kPlanRetrySteps;
      return;
    }
    e.plan = std::move(r.plan);
    e.plan_t = t;
  }
  const int at = t - e.plan_t;
  for (int i = 0; i < e.n; ++i) {
    if (sim.done()[i]) continue;
    e.expert_actions[static_cast<size_t>(i)] =
        static_cast<uint8_t>(action_between(*e.map, e.plan.at(i, at), e.plan.at(i, at + 1)));
    e.expert_planned[static_cast<size_t>(i)] = 1;
  }
}

void RolloutWorker::regroup() {
  std::map<Featuriser*, size_t> index;
  groups_.clear();
  for (int k = 0; k < num_envs(); ++k) {
    Env& e = *envs_[static_cast<size_t>(k)];
    auto [it, fresh] = index.emplace(e.featuriser.get(), groups_.size());
    if (fresh) {
      groups_.emplace_back();
      groups_.back().featuriser = e.featuriser.get();
      groups_.back().n = e.n;
    }
    groups_[it->second].envs.push_back(k);
  }
  for (Group& g : groups_) {
    g.views.resize(g.envs.size());
    g.sampled = torch::zeros({static_cast<int64_t>(g.envs.size()) * g.n, 1}, torch::kInt64);
  }
  regroup_ = false;
}

void RolloutWorker::infer() {
  if (regroup_) regroup();
  for (Group& g : groups_) {
    const int count = static_cast<int>(g.envs.size());
    for (int b = 0; b < count; ++b) {
      const Env& e = *envs_[static_cast<size_t>(g.envs[b])];
      const WarehouseSim& sim = *e.sim;
      g.views[b] = SceneView{sim.positions(), sim.goals(), sim.done(), g.n};
      // The expert has planned this state already (label_expert): its
      // priorities are still the ones record_state wrote.
      g.views[b].priority =
          options_.features.pibt_priority ? e.expert->priorities() : sim.priority();
      if (options_.features.hold_unsafe_goals) g.views[b].held = e.expert->held();
    }
    g.featuriser->featurise(g.views.data(), count, g.batch);
    ModelInputs in = wrap_inputs(g.batch, g.featuriser->map_tensors());
    in.reserve = model_->reserved();
    torch::Tensor values;
    // Where the expert drives, its moves are the ones taken (and, ranked,
    // the ones the robots below read).
    const auto expert_move = [&](int64_t row) -> int64_t {
      const Env& e = *envs_[static_cast<size_t>(g.envs[row / g.n])];
      if (!e.expert_drives) return -1;
      const uint8_t label = e.expert_actions[static_cast<size_t>(row % g.n)];
      return label != kNoLabel ? label : -1;
    };
    // features.hold_joint_arrivals: the expert, which planned this state,
    // checks each arrival against those chosen before it (PibtStepper's
    // joint arrivals); a move it rejects is drawn again without it.
    const auto parks = [&](const Env& e) {
      return options_.features.hold_joint_arrivals && !e.lifelong &&
             e.sim->config().goal_rule == GoalRule::kStay;
    };
    for (int b = 0; b < count; ++b) {
      Env& e = *envs_[static_cast<size_t>(g.envs[b])];
      if (parks(e)) e.expert->begin_arrivals(e.sim->positions());
    }
    const auto settle = [&](int64_t row, int64_t move, const torch::Tensor& probs) -> int64_t {
      Env& e = *envs_[static_cast<size_t>(g.envs[row / g.n])];
      if (!parks(e) || move == kWait) return move;
      const int i = static_cast<int>(row % g.n);
      const int32_t* next = e.map->next_table() + e.sim->positions()[i] * kNumActions;
      const int32_t goal = e.sim->goals()[i];
      if (next[move] == goal && expert_move(row) < 0 && !e.expert->arrival_fits(i)) {
        torch::Tensor rest = probs.clone();
        rest[move] = 0.0f;
        move = rest.sum().item<float>() > 0.0f
                   ? torch::multinomial(rest, 1, /*replacement=*/false, generator_).item<int64_t>()
                   : int64_t{kWait};
      }
      if (move != kWait && next[move] == goal) e.expert->note_arrival(i);
      return move;
    };
    torch::Tensor log_p;
    if (model_->ranked()) {
      const ActionChooser choose = [&](const torch::Tensor& logits, const int64_t* rows, int64_t k,
                                       int64_t* out) {
        const torch::Tensor probs = torch::softmax(logits, -1);
        const torch::Tensor drawn = torch::multinomial(probs, 1, /*replacement=*/false, generator_);
        const int64_t* d = drawn.data_ptr<int64_t>();
        for (int64_t t = 0; t < k; ++t) {
          const int64_t expert = expert_move(rows[t]);
          out[rows[t]] = settle(rows[t], expert >= 0 ? expert : d[t], probs[t]);
        }
      };
      const ModelOutput out = decide(*model_, in, choose);
      g.sampled.copy_(out.actions.reshape({count * g.n, 1}));
      log_p = torch::log_softmax(out.logits.reshape({count * g.n, kNumActions}), 1);
      values = out.values.contiguous();
    } else {
      const ModelOutput out = model_->forward(in);
      log_p = torch::log_softmax(out.logits.reshape({count * g.n, kNumActions}), 1);
      const torch::Tensor probs = log_p.exp();
      torch::multinomial_out(g.sampled, probs, 1, /*replacement=*/false, generator_);
      values = out.values.contiguous();
      int64_t* drawn = g.sampled.data_ptr<int64_t>();
      for (int64_t row = 0; row < int64_t{count} * g.n; ++row) {
        const int64_t expert = expert_move(row);
        drawn[row] = settle(row, expert >= 0 ? expert : drawn[row], probs[row]);
      }
    }
    for (int b = 0; b < count; ++b) {
      Env& e = *envs_[static_cast<size_t>(g.envs[b])];
      if (parks(e)) e.expert->end_arrivals();
    }
    const int64_t* a = g.sampled.data_ptr<int64_t>();
    const torch::Tensor chosen = log_p.gather(1, g.sampled).contiguous();
    const float* lp = chosen.data_ptr<float>();
    const float* v = values.data_ptr<float>();
    for (int b = 0; b < count; ++b) {
      Env& e = *envs_[static_cast<size_t>(g.envs[b])];
      for (int i = 0; i < g.n; ++i) {
        const size_t at = static_cast<size_t>(b) * g.n + i;
        e.actions[static_cast<size_t>(i)] = static_cast<uint8_t>(a[at]);
        e.log_probs[static_cast<size_t>(i)] = lp[at];
        e.values[static_cast<size_t>(i)] = v[at];
      }
    }
  }
}

void RolloutWorker::record_step(int k, int t) {
  Env& e = *envs_[static_cast<size_t>(k)];
  const WarehouseSim& sim = *e.sim;
  pb::TrajectoryChunk& c = chunks_[static_cast<size_t>(e.chunk)];
  const int local = t - e.t0, row = local * e.n;
  std::copy(e.actions.begin(), e.actions.end(), c.mutable_actions()->begin() + row);
  if (options_.imitation.enabled()) {
    std::copy(e.expert_actions.begin(), e.expert_actions.end(),
              c.mutable_expert_actions()->begin() + row);
  }
  if (options_.imitation.expert == Expert::kPp) {
    std::copy(e.expert_planned.begin(), e.expert_planned.end(),
              c.mutable_expert_planned()->begin() + row);
  }
  copy_into(c.mutable_log_probs(), row, e.log_probs.data(), e.n);
  copy_into(c.mutable_values(), row, e.values.data(), e.n);
  copy_into(c.mutable_rewards(), row, sim.rewards(), e.n);
  for (int i = 0; i < e.n; ++i) e.ret += sim.rewards()[i];
  if (!sim.over()) return;
  pb::EpisodeEnd* end = c.add_episode_ends();
  end->set_step(static_cast<uint32_t>(local));
  end->set_truncated(std::any_of(sim.done(), sim.done() + e.n, [](uint8_t d) { return !d; }));
  end->mutable_final_positions()->Add(sim.positions(), sim.positions() + e.n);
  end->mutable_final_goals()->Add(sim.goals(), sim.goals() + e.n);
  end->mutable_final_done()->assign(reinterpret_cast<const char*>(sim.done()),
                                    static_cast<size_t>(e.n));
  if (options_.features.priority) {
    const float* p = priorities(k);
    end->mutable_final_priority()->Add(p, p + e.n);
  }
  const EpisodeMetrics& m = sim.metrics();
  fill_summary(m, e.ret, end->mutable_metrics());
  end->mutable_metrics()->set_lifelong(sim.config().lifelong_goals);
  ++episodes_;
  if (floors_) {
    // The chunk ends with its floor's episode: its last state is the final one.
    // Lifelong episodes end at the time limit, their success is not the curriculum's.
    if (!e.lifelong) floors_->record(m.robots ? 100.0 * m.arrived / m.robots : 0.0);
    record_state(k, t + 1);
    close_chunk(k, local + 1);
    reset_env(k);
    if (t + 1 < options_.chunk_steps) open_chunk(k, t + 1);
  } else {
    reset_env(k);
  }
}

const std::vector<pb::TrajectoryChunk>& RolloutWorker::collect() {
  take_pending_policy();
  if (!model_) throw std::logic_error("RolloutWorker::collect: no policy yet (set_policy)");
  torch::NoGradGuard no_grad;
  used_ = 0;
  for (int k = 0; k < num_envs(); ++k) open_chunk(k, 0);
  for (int t = 0; t < options_.chunk_steps; ++t) {
    for (int k = 0; k < num_envs(); ++k) {
      record_state(k, t);
      if (expert_runs()) label_expert(k);
    }
    infer();
    for (int k = 0; k < num_envs(); ++k) {
      Env& e = *envs_[static_cast<size_t>(k)];
      e.sim->step(e.actions.data());
      record_step(k, t);
    }
    env_steps_ += static_cast<uint64_t>(num_envs());
    if (step_hook_) step_hook_();
  }
  for (int k = 0; k < num_envs(); ++k) {
    const Env& e = *envs_[static_cast<size_t>(k)];
    if (e.chunk < 0) continue;
    record_state(k, options_.chunk_steps);
    close_chunk(k, options_.chunk_steps - e.t0);
  }
  chunks_.resize(used_);  // the same size every collect on the run's map: nothing freed
  return chunks_;
}

}  // namespace gp
