// RolloutWorker: chunks agree with an independent replay of the simulator
// (positions follow the actions under the sim's rules, rewards, episode ends
// with their final states and metrics), log-probabilities and values agree
// with the model, chunks pass the learner's validator, runs replay from the
// seed, and a policy swap - also from another thread mid-run - labels every
// chunk with the version that produced it. DISABLED_Bench prints rollout
// throughput on the 40x40 warehouse (--gtest_also_run_disabled_tests).

#include "actor/rollout_worker.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "floors/floor_cache.h"
#include "floors/floor_message.h"
#include "learner/chunk_validator.h"
#include "model/graphprox_net.h"
#include "model/make_model.h"
#include "model/torch_runtime.h"
#include "test_floors.h"
#include "test_maps.h"

namespace gp {
namespace {

using graphprox::proto::TrajectoryChunk;

constexpr int kRobots = 4, kEnvs = 3, kSteps = 10;

std::shared_ptr<const GridMap> small_map() {
  return test::map_from_rows({"........", "..@@....", "........", "....@@..", "........",
                              "..@.....", "........", "........"});
}

ActorCritic small_model(uint64_t seed) {
  torch::manual_seed(seed);
  GraphProxConfig c;
  c.layers = 2;
  c.width = 8;
  c.hidden = 16;
  c.actor_radius = 1;
  return GraphProxNet(c).ptr();
}

SimConfig short_episodes() {
  SimConfig s;
  s.max_steps = 12;  // some episodes end inside a chunk, some cross chunk boundaries
  return s;
}

constexpr uint64_t kModelHash = 0x3a11;

RolloutWorker make_worker(uint64_t seed) {
  const auto map = small_map();
  RolloutOptions o;
  o.actor_id = 5;
  o.num_envs = kEnvs;
  o.chunk_steps = kSteps;
  o.seed = seed;
  o.model_hash = kModelHash;
  return RolloutWorker(map, short_episodes(),
                       std::make_unique<RandomTaskSource>(map, kRobots, seed), o);
}

// log pi(a_t | s_t) and V(s_t) of every step of `c` by `model`, recomputed.
void model_outputs(const ActorCritic& model, const GridMap& map_ref, const TrajectoryChunk& c,
                   std::vector<float>& log_probs, std::vector<float>& values) {
  torch::NoGradGuard no_grad;
  Featuriser f(std::make_shared<const GridMap>(map_ref));
  std::vector<SceneView> scenes;
  const int n = static_cast<int>(c.num_robots());
  for (uint32_t t = 0; t < c.steps(); ++t) {
    scenes.push_back(SceneView{c.positions().data() + t * n, c.goals().data() + t * n,
                               reinterpret_cast<const uint8_t*>(c.done().data()) + t * n, n});
  }
  FeatureBatch batch;
  f.featurise(scenes.data(), static_cast<int>(scenes.size()), batch);
  const ModelOutput out = model->forward(wrap_inputs(batch, f.map_tensors()));
  std::vector<int64_t> acts(c.actions().begin(), c.actions().end());
  const torch::Tensor a = torch::tensor(acts).view({static_cast<int64_t>(c.steps()), n, 1});
  const torch::Tensor lp = torch::log_softmax(out.logits, -1).gather(2, a).contiguous();
  log_probs.assign(lp.data_ptr<float>(), lp.data_ptr<float>() + lp.numel());
  const torch::Tensor v = out.values.contiguous();
  values.assign(v.data_ptr<float>(), v.data_ptr<float>() + v.numel());
}

void expect_chunk_from(const ActorCritic& model, const GridMap& map, const TrajectoryChunk& c) {
  std::vector<float> lp, v;
  model_outputs(model, map, c, lp, v);
  ASSERT_EQ(lp.size(), static_cast<size_t>(c.log_probs_size()));
  for (size_t k = 0; k < lp.size(); ++k) {
    ASSERT_NEAR(c.log_probs(static_cast<int>(k)), lp[k], 1e-4) << "entry " << k;
    ASSERT_NEAR(c.values(static_cast<int>(k)), v[k], 1e-4) << "entry " << k;
    ASSERT_GT(lp[k], -50.0f) << "a masked action was sampled";
  }
}

class RolloutWorkerTest : public ::testing::Test {
 protected:
  void SetUp() override { configure_torch_runtime(1); }
};

TEST_F(RolloutWorkerTest, ChunksReplayTheSimulatorAndTheModel) {
  RolloutWorker worker = make_worker(11);
  const ActorCritic model = small_model(1);
  worker.set_policy(model, 4);
  const auto map = small_map();
  const ChunkValidator validator(*map, kModelHash, kRobots, kSteps);
  std::vector<std::vector<TrajectoryChunk>> per_env(kEnvs);
  for (int round = 0; round < 4; ++round) {
    const auto& chunks = worker.collect();
    ASSERT_EQ(chunks.size(), static_cast<size_t>(kEnvs));
    for (int k = 0; k < kEnvs; ++k) {
      const TrajectoryChunk& c = chunks[k];
      EXPECT_EQ(c.env_id(), static_cast<uint32_t>(k));
      EXPECT_EQ(c.actor_id(), 5u);
      EXPECT_EQ(c.policy_version(), 4u);
      const auto bad = validator.check(c);
      EXPECT_FALSE(bad.has_value()) << drop_reason_name(bad->reason) << ": " << bad->detail;
      expect_chunk_from(model, *map, c);
      per_env[k].push_back(c);
    }
  }
  EXPECT_EQ(worker.env_steps(), static_cast<uint64_t>(4 * kSteps * kEnvs));

  int episodes_seen = 0, truncated_seen = 0;
  const int n = kRobots;
  for (int k = 0; k < kEnvs; ++k) {
    WarehouseSim sim(map, short_episodes(), kRobots, 0);
    const auto start = [&](const TrajectoryChunk& c, int t) {
      Task task;
      task.starts.assign(c.positions().begin() + t * n, c.positions().begin() + (t + 1) * n);
      task.goals.assign(c.goals().begin() + t * n, c.goals().begin() + (t + 1) * n);
      sim.reset(task);
    };
    ASSERT_EQ(per_env[k][0].first_episode_step(), 0u);
    start(per_env[k][0], 0);
    for (const TrajectoryChunk& c : per_env[k]) {
      EXPECT_EQ(c.first_episode_step(), static_cast<uint32_t>(sim.t()));
      for (int i = 0; i < n; ++i) ASSERT_EQ(c.positions(i), sim.positions()[i]);
      int e = 0;
      for (int t = 0; t < kSteps; ++t) {
        const auto* a = reinterpret_cast<const uint8_t*>(c.actions().data()) + t * n;
        for (int i = 0; i < n; ++i) {
          if (sim.done()[i]) {
            EXPECT_EQ(a[i], kWait) << "a done robot may only wait";
          }
        }
        sim.step(a);
        for (int i = 0; i < n; ++i) ASSERT_FLOAT_EQ(c.rewards(t * n + i), sim.rewards()[i]);
        const bool ends = e < c.episode_ends_size() && c.episode_ends(e).step() == uint32_t(t);
        ASSERT_EQ(ends, sim.over()) << "env " << k << " step " << t;
        if (ends) {
          const auto& end = c.episode_ends(e++);
          ++episodes_seen;
          truncated_seen += end.truncated();
          for (int i = 0; i < n; ++i) {
            EXPECT_EQ(end.final_positions(i), sim.positions()[i]);
            EXPECT_EQ(static_cast<uint8_t>(end.final_done()[i]), sim.done()[i]);
          }
          EXPECT_EQ(end.truncated(), sim.metrics().arrived < n);
          EXPECT_EQ(end.metrics().arrived(), static_cast<uint32_t>(sim.metrics().arrived));
          EXPECT_EQ(end.metrics().steps(), static_cast<uint32_t>(sim.metrics().steps));
          EXPECT_EQ(end.metrics().collisions(), static_cast<uint64_t>(sim.metrics().collisions()));
          EXPECT_EQ(end.metrics().walled_off(), static_cast<uint32_t>(sim.metrics().walled_off));
          start(c, t + 1);  // the next state is the new episode's first
        } else {
          for (int i = 0; i < n; ++i) {
            ASSERT_EQ(c.positions((t + 1) * n + i), sim.positions()[i]) << "step " << t;
            ASSERT_EQ(static_cast<uint8_t>(c.done()[(t + 1) * n + i]), sim.done()[i]);
          }
        }
      }
      EXPECT_EQ(e, c.episode_ends_size());
    }
  }
  EXPECT_GT(episodes_seen, 0);
  EXPECT_GT(truncated_seen, 0);
  EXPECT_EQ(worker.episodes_finished(), static_cast<uint64_t>(episodes_seen));
}

TEST_F(RolloutWorkerTest, ReplaysFromItsSeed) {
  const ActorCritic model = small_model(2);
  RolloutWorker a = make_worker(3), b = make_worker(3), c = make_worker(4);
  for (auto* w : {&a, &b, &c}) w->set_policy(model, 1);
  for (int round = 0; round < 2; ++round) {
    const auto& ca = a.collect();
    const auto& cb = b.collect();
    const auto& cc = c.collect();
    for (int k = 0; k < kEnvs; ++k) {
      EXPECT_EQ(ca[k].SerializeAsString(), cb[k].SerializeAsString());
      EXPECT_NE(ca[k].SerializeAsString(), cc[k].SerializeAsString());
    }
  }
}

TEST_F(RolloutWorkerTest, NeedsAPolicy) {
  RolloutWorker w = make_worker(1);
  EXPECT_FALSE(w.has_policy());
  EXPECT_EQ(w.policy_version(), 0u);
  EXPECT_THROW(w.collect(), std::logic_error);
}

TEST_F(RolloutWorkerTest, TheStepHookRunsAfterEveryStepOfACollect) {
  RolloutWorker w = make_worker(2);
  w.set_policy(small_model(1), 1);
  std::vector<uint64_t> steps_seen;
  w.set_step_hook([&] { steps_seen.push_back(w.env_steps()); });
  w.collect();
  ASSERT_EQ(steps_seen.size(), static_cast<size_t>(kSteps));
  for (int t = 0; t < kSteps; ++t)
    EXPECT_EQ(steps_seen[static_cast<size_t>(t)], static_cast<uint64_t>((t + 1) * kEnvs));
}

TEST_F(RolloutWorkerTest, PolicySwapLabelsChunksWithTheirVersion) {
  const auto map = small_map();
  const ActorCritic m1 = small_model(7), m2 = small_model(8);
  RolloutWorker w = make_worker(9);
  w.set_policy(m1, 1);
  for (const auto& c : w.collect()) {
    EXPECT_EQ(c.policy_version(), 1u);
    expect_chunk_from(m1, *map, c);
  }
  w.set_policy(m2, 2);
  EXPECT_EQ(w.policy_version(), 2u);
  for (const auto& c : w.collect()) {
    EXPECT_EQ(c.policy_version(), 2u);
    expect_chunk_from(m2, *map, c);
  }
}

TEST_F(RolloutWorkerTest, SwapFromAnotherThreadTakesEffectBetweenChunks) {
  const auto map = small_map();
  const std::vector<ActorCritic> models = {small_model(7), small_model(8)};
  RolloutWorker w = make_worker(10);
  w.set_policy(models[0], 100);
  std::atomic<bool> stop{false};
  std::thread swapper([&] {
    for (uint64_t v = 101; !stop; ++v) {
      w.set_policy(models[v % 2], v);
      std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
  });
  std::vector<uint64_t> versions;
  for (int round = 0; round < 8; ++round) {
    const auto& chunks = w.collect();
    for (const auto& c : chunks) {
      EXPECT_EQ(c.policy_version(), chunks[0].policy_version()) << "one policy per collect";
      expect_chunk_from(models[c.policy_version() % 2], *map, c);
    }
    versions.push_back(chunks[0].policy_version());
  }
  stop = true;
  swapper.join();
  for (size_t r = 1; r < versions.size(); ++r) EXPECT_GE(versions[r], versions[r - 1]);
  EXPECT_GT(versions.back(), versions.front());
}

RolloutOptions floors_options(uint64_t seed, double expert_episodes) {
  RolloutOptions o;
  o.actor_id = 2;
  o.num_envs = kEnvs;
  o.chunk_steps = kSteps;
  o.seed = seed;
  o.model_hash = kModelHash;
  o.imitation.expert = Expert::kPibt;
  o.imitation.expert_episodes = expert_episodes;
  o.floors = test::small_floors(8, 12, 0.05, 0.2, 6);
  return o;
}

RolloutWorker floors_worker(uint64_t seed, double expert_episodes, int max_steps = 12) {
  SimConfig sim;
  sim.max_steps = max_steps;
  return RolloutWorker(small_map(), sim, nullptr, floors_options(seed, expert_episodes));
}

// The learner's checks for the chunks of a worker with floors_options(), whose
// model reads `features`.
ChunkValidator floors_validator(FloorCache* cache, const FeatureSpec& features = {}) {
  ChunkValidator v(*small_map(), kModelHash, kRobots, kSteps);
  v.expect_floors(cache, 6);
  v.expect_expert_actions();
  if (features.priority) v.expect_priorities();
  if (features.hold_unsafe_goals) v.expect_held();
  return v;
}

TEST_F(RolloutWorkerTest, TrainingFloorChunksCarryTheirFloorAndEndWithTheirEpisode) {
  RolloutWorker worker = floors_worker(5, 0.0);
  const ActorCritic model = small_model(3);
  worker.set_policy(model, 1);
  FloorCache cache;
  const ChunkValidator validator = floors_validator(&cache);
  std::set<uint64_t> floors;
  int ended = 0;
  for (int round = 0; round < 4; ++round) {
    std::vector<int> steps_of_env(kEnvs, 0);
    for (const TrajectoryChunk& c : worker.collect()) {
      ASSERT_TRUE(c.has_floor());
      const GridMap floor = read_floor(c.floor());
      ASSERT_EQ(floor.fingerprint(), c.map_hash());
      floors.insert(c.map_hash());
      const auto rejection = validator.check(c);
      ASSERT_FALSE(rejection) << rejection->detail;
      steps_of_env[c.env_id()] += static_cast<int>(c.steps());
      // A chunk holds at most one episode end, at its last step: the next
      // episode is on another floor.
      ASSERT_LE(c.episode_ends_size(), 1);
      if (c.episode_ends_size() == 1) {
        EXPECT_EQ(c.episode_ends(0).step() + 1, c.steps());
        const int n = static_cast<int>(c.num_robots());
        for (int i = 0; i < n; ++i) {
          EXPECT_EQ(c.positions(static_cast<int>(c.steps()) * n + i),
                    c.episode_ends(0).final_positions(i));
        }
        ++ended;
      }
      expect_chunk_from(model, floor, c);
    }
    for (int k = 0; k < kEnvs; ++k) EXPECT_EQ(steps_of_env[k], kSteps) << "env " << k;
  }
  EXPECT_GT(ended, 3);
  EXPECT_GT(floors.size(), 4u) << "a new floor per episode";
  EXPECT_GT(worker.density_bound(), 0.0);
}

TEST_F(RolloutWorkerTest, ExpertEpisodesFollowPibtWithoutCollisions) {
  RolloutWorker worker = floors_worker(6, 1.0, 64);
  worker.set_policy(small_model(4), 1);
  int arrived = 0, robots = 0;
  for (int round = 0; round < 12; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      ASSERT_EQ(c.actions(), c.expert_actions()) << "every episode is the expert's";
      const GridMap floor = read_floor(c.floor());
      const int n = static_cast<int>(c.num_robots());
      for (uint32_t t = 0; t < c.steps(); ++t) {
        for (int i = 0; i < n; ++i) {
          const int from = c.positions(static_cast<int>(t) * n + i);
          const int to = c.positions(static_cast<int>(t + 1) * n + i);
          const int a = static_cast<uint8_t>(c.expert_actions()[t * n + i]);
          // PIBT's joint move is conflict-free, so the simulator executes it as it is.
          EXPECT_EQ(floor.next(from, a), to) << "step " << t << " robot " << i;
        }
      }
      for (const auto& e : c.episode_ends()) {
        EXPECT_EQ(e.metrics().collisions(), 0u);
        arrived += static_cast<int>(e.metrics().arrived());
        robots += static_cast<int>(e.metrics().robots());
      }
    }
  }
  ASSERT_GT(robots, 0);
  EXPECT_GT(static_cast<double>(arrived) / robots, 0.9) << arrived << " of " << robots;
}

// Robot i's move in step t of chunk c under `actions` (expert_actions or actions).
int moved_to(const GridMap& floor, const TrajectoryChunk& c, const std::string& actions, uint32_t t,
             int i) {
  const int n = static_cast<int>(c.num_robots());
  return floor.next(c.positions(static_cast<int>(t) * n + i),
                    static_cast<uint8_t>(actions[t * n + i]));
}

// A worker on training floors labelled by prioritised plans (64-step episodes).
RolloutWorker plan_labelled_worker(uint64_t seed, double expert_episodes,
                                   double lifelong_fraction = 0.0) {
  RolloutOptions o = floors_options(seed, expert_episodes);
  o.imitation.expert = Expert::kPp;
  o.floors->lifelong_fraction = lifelong_fraction;
  SimConfig sim;
  sim.max_steps = 64;
  return RolloutWorker(small_map(), sim, nullptr, o);
}

TEST_F(RolloutWorkerTest, PrioritisedPlanEpisodesBringEveryRobotHome) {
  RolloutWorker worker = plan_labelled_worker(6, 1.0);
  worker.set_policy(small_model(4), 1);
  int episodes = 0;
  for (int round = 0; round < 12; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      ASSERT_EQ(c.actions(), c.expert_actions()) << "every episode is the expert's";
      const GridMap floor = read_floor(c.floor());
      const int n = static_cast<int>(c.num_robots());
      for (uint32_t t = 0; t < c.steps(); ++t)
        for (int i = 0; i < n; ++i)
          EXPECT_EQ(moved_to(floor, c, c.expert_actions(), t, i),
                    c.positions(static_cast<int>(t + 1) * n + i))
              << "step " << t << " robot " << i;
      for (const auto& e : c.episode_ends()) {
        // The plan is conflict-free and ends with every robot on its goal.
        EXPECT_EQ(e.metrics().collisions(), 0u);
        EXPECT_EQ(e.metrics().arrived(), e.metrics().robots());
        ++episodes;
      }
    }
  }
  EXPECT_GT(episodes, 10);
  // Robots that follow a plan never need another: at most one found per
  // episode begun (where none is found, PIBT drives and a plan is tried
  // again later).
  const uint64_t found = worker.plans_tried() - worker.plans_failed();
  EXPECT_GT(found, static_cast<uint64_t>(episodes) / 2);
  EXPECT_LE(found, static_cast<uint64_t>(episodes + kEnvs));
}

TEST_F(RolloutWorkerTest, PrioritisedPlanLabelsOfThePolicysStatesAreAJointMoveWithoutConflicts) {
  RolloutWorker worker = plan_labelled_worker(7, 0.0);
  worker.set_policy(small_model(5), 1);
  int steps = 0, labelled = 0, planned = 0, unlabelled = 0, disagreements = 0;
  for (int round = 0; round < 6; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      const GridMap floor = read_floor(c.floor());
      const int n = static_cast<int>(c.num_robots());
      ASSERT_EQ(c.expert_planned().size(), c.expert_actions().size());
      for (uint32_t t = 0; t < c.steps(); ++t) {
        ++steps;
        const auto label = [&](int i) {
          return static_cast<uint8_t>(c.expert_actions()[t * n + i]);
        };
        // A state's labels are all the plan's (flagged) or all PIBT's.
        std::set<char> flags;
        for (int i = 0; i < n; ++i)
          if (!c.done()[t * n + i] && label(i) != kNoLabel)
            flags.insert(c.expert_planned()[t * n + i]);
        ASSERT_LE(flags.size(), 1u) << "step " << t;
        planned += flags.count(1) > 0;
        for (int i = 0; i < n; ++i) {
          if (label(i) == kNoLabel) {
            EXPECT_EQ(c.expert_planned()[t * n + i], 0);
          }
        }
        const bool done_all = [&] {
          for (int i = 0; i < n; ++i)
            if (!c.done()[t * n + i]) return false;
          return true;
        }();
        bool none = !done_all;
        for (int i = 0; i < n; ++i) none = none && (c.done()[t * n + i] || label(i) == kNoLabel);
        if (none) {  // between plans: no robot has a label
          ++unlabelled;
          continue;
        }
        ++labelled;
        std::set<int> taken;
        for (int i = 0; i < n; ++i) {
          ASSERT_NE(label(i), kNoLabel) << "a state half labelled, step " << t;
          const int to = moved_to(floor, c, c.expert_actions(), t, i);
          ASSERT_GE(to, 0) << "an illegal label, step " << t << " robot " << i;
          EXPECT_TRUE(taken.insert(to).second) << "two labels meet, step " << t;
          for (int j = 0; j < i; ++j) {
            const int from_i = c.positions(static_cast<int>(t) * n + i);
            const int from_j = c.positions(static_cast<int>(t) * n + j);
            EXPECT_FALSE(to == from_j && moved_to(floor, c, c.expert_actions(), t, j) == from_i &&
                         from_i != from_j)
                << "two labels swap, step " << t;
          }
        }
        for (int i = 0; i < n; ++i)
          disagreements += c.actions()[t * n + i] != c.expert_actions()[t * n + i];
      }
    }
  }
  EXPECT_GT(labelled, 20);
  // Every plan found labels at least the state it was made for.
  EXPECT_GE(static_cast<uint64_t>(planned), worker.plans_tried() - worker.plans_failed());
  EXPECT_GT(planned, 10) << "the plans' labels are flagged";
  EXPECT_GT(unlabelled, 20) << "the policy leaves its plans, and they are not made every step";
  EXPECT_GT(disagreements, 0) << "the policy drove: its moves are not the labels";
  // A plan every kReplanPeriod steps of an environment, or when an episode begins.
  EXPECT_GT(worker.plans_tried(), static_cast<uint64_t>(steps / RolloutWorker::kReplanPeriod));
  EXPECT_LT(worker.plans_tried(), static_cast<uint64_t>(steps / 2));
}

TEST_F(RolloutWorkerTest, PrioritisedPlanRunsLeaveLifelongEpisodesToPibtsUnflaggedLabels) {
  RolloutWorker worker = plan_labelled_worker(8, 0.0, 1.0);
  worker.set_policy(small_model(6), 1);
  int labels = 0;
  for (int round = 0; round < 2; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      ASSERT_EQ(c.expert_planned().size(), c.expert_actions().size());
      for (size_t k = 0; k < c.expert_actions().size(); ++k) {
        EXPECT_NE(static_cast<uint8_t>(c.expert_actions()[k]), kNoLabel);
        EXPECT_EQ(c.expert_planned()[k], 0);
        ++labels;
      }
    }
  }
  EXPECT_GT(labels, 100);
  EXPECT_EQ(worker.plans_tried(), 0u);
}

TEST_F(RolloutWorkerTest, LifelongTrainingEpisodesRunToTheLimitAndCountGoals) {
  RolloutOptions o = floors_options(7, 1.0);
  o.floors->lifelong_fraction = 1.0;
  // A curriculum that any one-shot episode would raise.
  o.floors->curriculum = true;
  o.floors->curriculum_start = 0.05;
  o.floors->curriculum_step = 0.05;
  o.floors->curriculum_success = 1.0;
  o.floors->curriculum_window = 1;
  SimConfig sim;
  sim.max_steps = 40;
  RolloutWorker worker(small_map(), sim, nullptr, o);
  worker.set_policy(small_model(5), 1);
  FloorCache cache;
  const ChunkValidator validator = floors_validator(&cache);
  int64_t goals = 0;
  int ended = 0, goal_changes = 0;
  for (int round = 0; round < 10; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      const auto rejection = validator.check(c);
      ASSERT_FALSE(rejection) << rejection->detail;
      ASSERT_EQ(c.actions(), c.expert_actions()) << "every episode is the expert's";
      const int n = static_cast<int>(c.num_robots());
      for (uint32_t t = 0; t + 1 < c.steps(); ++t)
        for (int i = 0; i < n; ++i)
          goal_changes +=
              c.goals(static_cast<int>(t) * n + i) != c.goals(static_cast<int>(t + 1) * n + i);
      for (const auto& e : c.episode_ends()) {
        EXPECT_TRUE(e.metrics().lifelong());
        EXPECT_TRUE(e.truncated()) << "a lifelong episode ends at its time limit";
        EXPECT_EQ(e.metrics().steps(), 40u);
        EXPECT_EQ(e.metrics().collisions(), 0u);
        goals += static_cast<int64_t>(e.metrics().goals_reached());
        ++ended;
      }
    }
  }
  EXPECT_GT(ended, 3);
  EXPECT_GT(goals, ended) << "PIBT reaches more than one goal per episode";
  EXPECT_GT(goal_changes, 0) << "goals change inside chunks";
  // The curriculum only listens to one-shot episodes.
  EXPECT_DOUBLE_EQ(worker.density_bound(), 0.05);
}

TEST_F(RolloutWorkerTest, TrainingFloorsReplayFromTheSeed) {
  const ActorCritic model = small_model(2);
  RolloutWorker a = floors_worker(8, 0.5), b = floors_worker(8, 0.5);
  a.set_policy(model, 1);
  b.set_policy(model, 1);
  for (int round = 0; round < 3; ++round) {
    const auto& ca = a.collect();
    const auto& cb = b.collect();
    ASSERT_EQ(ca.size(), cb.size());
    for (size_t k = 0; k < ca.size(); ++k) {
      EXPECT_EQ(ca[k].SerializeAsString(), cb[k].SerializeAsString());
    }
  }
}

// A one-layer GraphProx spec reading scale-free features with priorities,
// taken from PIBT with `pibt`, which also holds robots back with `hold`.
ModelSpec priority_spec(bool pibt, bool hold) {
  ModelSpec spec;
  spec.graphprox.layers = 1;
  spec.graphprox.width = 8;
  spec.graphprox.hidden = 16;
  spec.features.priority = spec.features.scale_free = true;
  spec.features.pibt_priority = pibt;
  spec.features.hold_unsafe_goals = hold;
  spec.derive_widths();
  return spec;
}

// Dense training floors and 40-step episodes, where PIBT holds robots back.
RolloutWorker dense_floors_worker(const ModelSpec& spec, RolloutOptions o) {
  o.floors = test::small_floors(8, 12, 0.2, 0.35, 6);
  o.features = spec.features;
  SimConfig sim;
  sim.max_steps = 40;
  return RolloutWorker(small_map(), sim, nullptr, o);
}

TEST_F(RolloutWorkerTest, PrioritiesTravelWithTheChunks) {
  const ModelSpec spec = priority_spec(false, false);
  RolloutOptions o = floors_options(12, 0.0);
  o.features = spec.features;
  RolloutWorker worker(small_map(), short_episodes(), nullptr, o);
  torch::manual_seed(3);
  worker.set_policy(make_model(spec), 1);
  FloorCache cache;
  const ChunkValidator validator = floors_validator(&cache, spec.features);
  int checked = 0;
  for (int round = 0; round < 3; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      const int n = static_cast<int>(c.num_robots());
      ASSERT_EQ(c.priority_size(), static_cast<int>(c.steps() + 1) * n);
      const auto rejection = validator.check(c);
      ASSERT_FALSE(rejection) << rejection->detail;
      const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
      for (uint32_t t = 0; t < c.steps(); ++t) {
        for (int i = 0; i < n; ++i) {
          const float p0 = c.priority(static_cast<int>(t) * n + i);
          const float p1 = c.priority(static_cast<int>(t + 1) * n + i);
          ASSERT_GE(p0, 0.0f);
          if (done[(t + 1) * n + i]) continue;
          // Same episode, not arrived: one more step since its last goal, the same tie.
          EXPECT_NEAR(p1, p0 + 1.0f, 1e-5f) << "step " << t << " robot " << i;
          ++checked;
        }
      }
      for (const auto& e : c.episode_ends()) EXPECT_EQ(e.final_priority_size(), n);
      TrajectoryChunk stripped = c;
      stripped.clear_priority();
      ASSERT_TRUE(validator.check(stripped));
      EXPECT_EQ(drop_reason_name(validator.check(stripped)->reason), std::string("size"));
    }
  }
  EXPECT_GT(checked, 50);
}

// Ranked intents, and reserved ones as well: the actor samples wave by wave,
// and a chunk's log-probs are what the network gives with the chunk's own
// moves committed (what the learner computes; reserved, under the same
// mask), not what it gives simultaneously.
TEST_F(RolloutWorkerTest, RankedChunksReplayWithTheirMovesCommitted) {
  for (const bool reserved : {false, true}) {
    SCOPED_TRACE(reserved ? "reserved" : "ranked");
    ModelSpec spec = priority_spec(false, false);
    spec.graphprox.intent_rounds = 1;
    spec.graphprox.ranked_intents = true;
    spec.graphprox.reserved_intents = reserved;
    const auto map = small_map();
    RolloutOptions o;
    o.num_envs = 2;
    o.chunk_steps = kSteps;
    o.seed = 17;
    o.features = spec.features;
    RolloutWorker worker(map, short_episodes(), std::make_unique<RandomTaskSource>(map, 12, 17), o);
    torch::manual_seed(5);
    const ActorCritic model = make_model(spec);
    {
      torch::NoGradGuard no_grad;
      for (auto& p : model->named_parameters())
        if (p.key().rfind("intent.4.", 0) == 0) p.value().normal_(0.0, 0.5);
    }
    ASSERT_TRUE(model->ranked());
    ASSERT_EQ(model->reserved(), reserved);
    worker.set_policy(model, 1);
    torch::NoGradGuard no_grad;
    Featuriser f(map, spec.features);
    double apart = 0.0;
    for (int round = 0; round < 2; ++round) {
      for (const TrajectoryChunk& c : worker.collect()) {
        const int n = static_cast<int>(c.num_robots()), steps = static_cast<int>(c.steps());
        std::vector<SceneView> scenes;
        for (int t = 0; t < steps; ++t) {
          SceneView v{c.positions().data() + t * n, c.goals().data() + t * n,
                      reinterpret_cast<const uint8_t*>(c.done().data()) + t * n, n};
          v.priority = c.priority().data() + t * n;
          scenes.push_back(v);
        }
        FeatureBatch batch;
        f.featurise(scenes.data(), steps, batch);
        ModelInputs in = wrap_inputs(batch, f.map_tensors());
        const torch::Tensor simultaneous = model->forward(in).logits;
        std::vector<int64_t> moves(c.actions().begin(), c.actions().end());
        in.committed = torch::from_blob(moves.data(), {steps, n}, torch::kInt64);
        in.reserve = reserved;
        const torch::Tensor a = in.committed.unsqueeze(2);
        const torch::Tensor lp = torch::log_softmax(model->forward(in).logits, -1).gather(2, a);
        const torch::Tensor lp_sim = torch::log_softmax(simultaneous, -1).gather(2, a);
        const float* got = lp.contiguous().data_ptr<float>();
        for (int k = 0; k < steps * n; ++k)
          ASSERT_NEAR(c.log_probs(k), got[k], 1e-4) << "entry " << k;
        apart = std::max(apart, (lp - lp_sim).abs().max().item<double>());
      }
    }
    EXPECT_GT(apart, 1e-3);
  }
}

TEST_F(RolloutWorkerTest, PibtPrioritiesAreTheExpertsOrderWithoutImitation) {
  // features.pibt_priority without imitation labels: the expert still runs
  // beside the robots, and the chunks carry its order. Each robot off its
  // goal gains one whole step per step, except where PIBT holds it back
  // (elapsed 0), which the simulator's priorities never show.
  const ModelSpec spec = priority_spec(true, false);
  RolloutOptions o = floors_options(13, 0.0);
  o.imitation.expert = Expert::kNone;
  RolloutWorker worker = dense_floors_worker(spec, o);
  torch::manual_seed(4);
  worker.set_policy(make_model(spec), 1);
  int grew = 0, held = 0;
  for (int round = 0; round < 4; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      const int n = static_cast<int>(c.num_robots());
      ASSERT_EQ(c.priority_size(), static_cast<int>(c.steps() + 1) * n);
      EXPECT_TRUE(c.expert_actions().empty());
      const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
      for (uint32_t t = 0; t < c.steps(); ++t) {
        for (int i = 0; i < n; ++i) {
          const float p0 = c.priority(static_cast<int>(t) * n + i);
          const float p1 = c.priority(static_cast<int>(t + 1) * n + i);
          if (done[(t + 1) * n + i]) continue;
          if (p1 < 1.0f) {
            ++held;  // lifelong episodes are off: no new goals
            continue;
          }
          ASSERT_EQ(std::floor(p1), std::floor(p0) + 1.0f) << "step " << t << " robot " << i;
          ++grew;
        }
      }
    }
  }
  EXPECT_GT(grew, 50);
  EXPECT_GT(held, 0) << "no robot was held back: the expert's order is not covered";
}

// features.hold_unsafe_goals: the chunks carry the expert's held flags, and
// neither the policy's actions nor the expert's labels (half the episodes
// follow the expert) ever move a held robot onto its goal, though held robots
// stand next to their goals often enough for that to be tested.
TEST_F(RolloutWorkerTest, HeldRobotsNeverStepOntoTheirGoals) {
  const ModelSpec spec = priority_spec(true, true);
  RolloutWorker worker = dense_floors_worker(spec, floors_options(17, 0.5));
  torch::manual_seed(5);
  worker.set_policy(make_model(spec), 1);
  FloorCache cache;
  const ChunkValidator validator = floors_validator(&cache, spec.features);
  int held_beside_goal = 0;
  for (int round = 0; round < 6; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      const auto rejection = validator.check(c);
      ASSERT_FALSE(rejection) << rejection->detail;
      const GridMap map = read_floor(c.floor());
      const int n = static_cast<int>(c.num_robots());
      ASSERT_EQ(c.held().size(), static_cast<size_t>(c.steps() + 1) * n);
      const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
      const auto* held = reinterpret_cast<const uint8_t*>(c.held().data());
      for (uint32_t t = 0; t < c.steps(); ++t) {
        for (int i = 0; i < n; ++i) {
          const size_t k = static_cast<size_t>(t) * n + i;
          if (done[k] || !held[k]) continue;
          EXPECT_LT(c.priority(static_cast<int>(k)), 1.0f) << "a held robot reads 0 steps";
          const int pos = c.positions(static_cast<int>(k)), goal = c.goals(static_cast<int>(k));
          bool beside = false;
          for (int a = 1; a < kNumActions; ++a) beside = beside || map.next(pos, a) == goal;
          held_beside_goal += beside;
          const auto act = static_cast<uint8_t>(c.actions()[k]);
          const auto label = static_cast<uint8_t>(c.expert_actions()[k]);
          EXPECT_NE(map.next(pos, act), goal) << "step " << t << " robot " << i;
          EXPECT_NE(map.next(pos, label), goal) << "step " << t << " robot " << i;
        }
      }
      for (const float lp : c.log_probs()) ASSERT_GT(lp, -50.0f) << "a masked action was taken";
    }
  }
  EXPECT_GT(held_beside_goal, 10);
}

// features.hold_patience: a robot's held flag stays up for at most that many
// states in a row, after which the robot the expert still holds back (it
// reads 0 steps) may step onto its goal.
TEST_F(RolloutWorkerTest, HoldPatienceLetsGoOfRobotsHeldTooLong) {
  ModelSpec spec = priority_spec(true, true);
  spec.features.hold_patience = 2;
  RolloutWorker worker = dense_floors_worker(spec, floors_options(17, 0.5));
  torch::manual_seed(5);
  worker.set_policy(make_model(spec), 1);
  FloorCache cache;
  const ChunkValidator validator = floors_validator(&cache, spec.features);
  int released = 0;
  for (int round = 0; round < 6; ++round) {
    for (const TrajectoryChunk& c : worker.collect()) {
      const auto rejection = validator.check(c);
      ASSERT_FALSE(rejection) << rejection->detail;
      const int n = static_cast<int>(c.num_robots());
      const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
      const auto* held = reinterpret_cast<const uint8_t*>(c.held().data());
      std::vector<int> run(static_cast<size_t>(n), 0);
      for (uint32_t t = 0; t <= c.steps(); ++t) {
        for (int i = 0; i < n; ++i) {
          const size_t k = static_cast<size_t>(t) * n + i;
          run[i] = held[k] ? run[i] + 1 : 0;
          EXPECT_LE(run[i], 2) << "state " << t << " robot " << i;
          released += !done[k] && !held[k] && c.priority(static_cast<int>(k)) < 1.0f;
        }
      }
    }
  }
  EXPECT_GT(released, 10) << "no robot was held for longer than the patience";
}

// features.hold_protected_stall reaches the actor's expert: with a limit of 1
// a robot stays held only while the robot it protects keeps coming closer,
// so fewer robot-states are held than without it, and a robot the expert
// still holds back (it reads 0 steps) is let go.
TEST_F(RolloutWorkerTest, ProtectedStallLetsGoOfHoldsThatNoLongerHelp) {
  const auto held_states = [&](int stall, int* released) {
    ModelSpec spec = priority_spec(true, true);
    spec.features.hold_protected_stall = stall;
    RolloutWorker worker = dense_floors_worker(spec, floors_options(17, 0.5));
    torch::manual_seed(5);
    worker.set_policy(make_model(spec), 1);
    FloorCache cache;
    const ChunkValidator validator = floors_validator(&cache, spec.features);
    int held_count = 0;
    *released = 0;
    for (int round = 0; round < 6; ++round) {
      for (const TrajectoryChunk& c : worker.collect()) {
        const auto rejection = validator.check(c);
        EXPECT_FALSE(rejection) << rejection->detail;
        const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
        const auto* held = reinterpret_cast<const uint8_t*>(c.held().data());
        const int states = static_cast<int>(c.held().size());
        for (int k = 0; k < states; ++k) {
          held_count += held[k];
          *released += !done[k] && !held[k] && c.priority(k) < 1.0f;
        }
      }
    }
    return held_count;
  };
  int released_plain = 0, released_limited = 0;
  const int plain = held_states(0, &released_plain);
  const int limited = held_states(1, &released_limited);
  EXPECT_GT(plain, 0);
  EXPECT_LT(limited, plain);
  EXPECT_GT(released_limited, released_plain);
}

// A policy that heads for the goal: logits of 8 per step closer (the
// distance deltas), so that robots arrive often and together.
class GoalSeeker final : public ActorCriticImpl {
 public:
  ModelOutput forward(const ModelInputs& in) override {
    const torch::Tensor delta =
        in.robot.slice(2, kRobotDistanceDelta, kRobotDistanceDelta + kNumActions);
    ModelOutput out;
    out.logits = (-8.0f * delta).masked_fill(in.action_mask == 0, kMaskedLogit);
    out.values = torch::zeros({in.robot.size(0), in.robot.size(1)});
    return out;
  }
};

// The same task every episode.
class OneTask final : public TaskSource {
 public:
  explicit OneTask(Task task) : task_(std::move(task)) {}
  int num_robots() const override { return task_.num_robots(); }
  void make(uint64_t, Task& out) override { out = task_; }
  std::string describe() const override { return "one task"; }
  std::unique_ptr<TaskSource> clone() const override { return std::make_unique<OneTask>(task_); }

 private:
  Task task_;
};

// features.hold_joint_arrivals reaches the actors. Robots 0 and 1 stand
// beside goals that close column 2 between them, robot 2 must cross it, and
// the policy heads for the goals: each arrival alone is safe, so without the
// option both robots arrive in the first step and wall robot 2 off; with it
// the second to choose waits, and no robot is ever walled off.
TEST_F(RolloutWorkerTest, JointArrivalsNeverWallARobotOff) {
  const auto map = test::map_from_rows({".....", "....."});
  const Task task = test::task_of(*map, {{3, 0, 2, 0}, {3, 1, 2, 1}, {0, 0, 4, 0}});
  const auto walls = [&](bool joint) {
    ModelSpec spec = priority_spec(true, true);
    spec.features.hold_joint_arrivals = joint;
    RolloutOptions o;
    o.num_envs = 2;
    o.chunk_steps = 4;
    o.seed = 3;
    o.model_hash = kModelHash;
    o.features = spec.features;
    SimConfig sim;
    sim.max_steps = 4;
    RolloutWorker worker(map, sim, std::make_unique<OneTask>(task), o);
    worker.set_policy(std::make_shared<GoalSeeker>(), 1);
    int walled = 0, arrivals = 0;
    for (int round = 0; round < 5; ++round) {
      for (const TrajectoryChunk& c : worker.collect()) {
        // Each chunk is one episode; robot 2 is walled off when it ends with
        // both column-2 goals taken and robot 2 left of them.
        EXPECT_EQ(c.episode_ends_size(), 1);
        if (c.episode_ends_size() != 1) continue;
        const auto& end = c.episode_ends(0);
        const auto* done = reinterpret_cast<const uint8_t*>(c.done().data());
        const auto* last = reinterpret_cast<const uint8_t*>(end.final_done().data());
        walled += last[0] && last[1] && map->x_of(end.final_positions(2)) < 2;
        for (uint32_t t = 0; t < c.steps(); ++t)
          for (int i = 0; i < 2; ++i) arrivals += !done[t * 3 + i] && done[(t + 1) * 3 + i];
      }
    }
    EXPECT_GT(arrivals, 0);
    return walled;
  };
  EXPECT_GT(walls(false), 0) << "the two robots never arrived together";
  EXPECT_EQ(walls(true), 0);
}

TEST_F(RolloutWorkerTest, DISABLED_Bench) {
  configure_torch_runtime(1);
  const RunSetup setup =
      load_run_config(std::string(GRAPHPROX_SOURCE_DIR) + "/configs/warehouse40-30.textproto");
  RolloutWorker w(setup, 0);
  torch::manual_seed(0);
  w.set_policy(GraphProxNet(GraphProxConfig{}).ptr(), 1);
  w.collect();  // warm-up: sizes buffers, fills distance tables
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t s0 = w.env_steps();
  int rounds = 0;
  double seconds = 0;
  while (seconds < 10.0) {
    w.collect();
    ++rounds;
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double steps = static_cast<double>(w.env_steps() - s0);
  std::printf(
      "rollout %s: K=%d, %d robots, T=%d, GraphProxNet defaults, 1 thread: %.0f env-steps/s "
      "(%.0f robot-steps/s), %d chunks of %d in %.1f s\n",
      setup.map_source.c_str(), setup.actor.envs, setup.robots, setup.actor.chunk_steps,
      steps / seconds, steps * setup.robots / seconds, rounds, setup.actor.envs, seconds);
}

}  // namespace
}  // namespace gp
