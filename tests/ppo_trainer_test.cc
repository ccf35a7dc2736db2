// PpoTrainer on fixed batches from a real rollout: an update lowers the
// clipped surrogate and raises the probability of positive-advantage actions;
// robots already done contribute nothing to any loss; the learning-rate
// schedule follows the env steps trained; ValueNorm takes in the returns; a
// trainer restored from a checkpoint's state continues bit for bit;
// imitation on labelled chunks of many floors (a ragged batch) moves the
// policy towards the expert.
// DISABLED_Bench prints the update throughput on the 40x40 warehouse.

#include "learner/ppo_trainer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "actor/rollout_worker.h"
#include "floors/floor_message.h"
#include "learner/trainer_state.h"
#include "model/graphprox_net.h"
#include "model/torch_runtime.h"
#include "test_floors.h"
#include "test_maps.h"
#include "test_rollouts.h"

namespace gp {
namespace {

constexpr int kRobots = test::kRolloutRobots;
using test::copy_of;

std::shared_ptr<const GridMap> small_map() { return test::rollout_map(); }
GraphProxConfig small_config() { return test::rollout_net_config(); }

// Two collects of 4 envs x 16 steps by `model`, seeded with `seed`.
RolloutBatch rollout(const ActorCritic& model, uint64_t seed) {
  return test::batch_of(test::rollout_chunks(model, seed));
}

// log pi(a | s) of every transition and robot by the model.
std::vector<float> log_probs(const ActorCritic& model, const RolloutBatch& b) {
  torch::NoGradGuard no_grad;
  Featuriser f(small_map());
  std::vector<SceneView> scenes;
  for (int j = 0; j < b.num_transitions(); ++j) scenes.push_back(b.scene(b.state_scene[j]));
  FeatureBatch fb;
  f.featurise(scenes.data(), static_cast<int>(scenes.size()), fb);
  const ModelOutput out = model->forward(wrap_inputs(fb, f.map_tensors()));
  std::vector<int64_t> acts(b.actions.begin(), b.actions.end());
  const torch::Tensor a = torch::tensor(acts).view({b.num_transitions(), kRobots, 1});
  const torch::Tensor lp = torch::log_softmax(out.logits, -1).gather(2, a).contiguous();
  return std::vector<float>(lp.data_ptr<float>(), lp.data_ptr<float>() + lp.numel());
}

class PpoTrainerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    configure_torch_runtime(1);
    torch::manual_seed(3);
    model = GraphProxNet(small_config()).ptr();
  }
  ActorCritic model;
};

bool same_parameters(const ActorCritic& a, const ActorCritic& b) {
  const auto pb = b->named_parameters();
  for (const auto& p : a->named_parameters())
    if (!torch::equal(p.value(), pb[p.key()])) return false;
  return true;
}

TEST_F(PpoTrainerTest, RestoredStateContinuesBitForBit) {
  const RolloutBatch b1 = rollout(model, 31), b2 = rollout(model, 32), b3 = rollout(model, 33);
  PpoConfig config;
  config.learning_rate = 1e-3;
  config.epochs = 2;
  config.minibatches = 4;
  PpoTrainer a(model, small_map(), config, 1);
  a.update(b1);
  graphprox::proto::Checkpoint saved;
  save_trainer_state(a, saved);
  const ActorCritic at_checkpoint = copy_of(model);
  a.update(b2);
  a.update(b3);

  // Another seed: only the restored shuffle state can make the runs agree.
  const ActorCritic resumed = copy_of(at_checkpoint);
  PpoTrainer b(resumed, small_map(), config, 99);
  restore_trainer_state(saved, b);
  EXPECT_EQ(b.env_steps(), saved.env_steps());
  EXPECT_DOUBLE_EQ(b.value_norm().running_mean, saved.value_norm_mean());
  b.update(b2);
  b.update(b3);
  EXPECT_TRUE(same_parameters(model, resumed));
  EXPECT_EQ(a.env_steps(), b.env_steps());
  EXPECT_DOUBLE_EQ(a.value_norm().running_mean, b.value_norm().running_mean);

  // Without the shuffle state (nor the optimiser's moments) the runs part.
  const ActorCritic fresh = copy_of(at_checkpoint);
  PpoTrainer c(fresh, small_map(), config, 99);
  c.update(b2);
  c.update(b3);
  EXPECT_FALSE(same_parameters(model, fresh));
}

TEST_F(PpoTrainerTest, RestoreRefusesAStateThatDoesNotFit) {
  PpoTrainer trainer(model, small_map(), PpoConfig{}, 1);
  graphprox::proto::Checkpoint c;
  save_trainer_state(trainer, c);
  graphprox::proto::Checkpoint bad_rng = c;
  bad_rng.add_trainer_rng(7);
  EXPECT_THROW(restore_trainer_state(bad_rng, trainer), std::runtime_error);
  graphprox::proto::Checkpoint bad_torch = c;
  bad_torch.set_torch_rng("short");
  EXPECT_THROW(restore_trainer_state(bad_torch, trainer), std::runtime_error);
  graphprox::proto::Checkpoint bad_optimizer = c;
  bad_optimizer.set_optimizer("not an archive");
  EXPECT_THROW(restore_trainer_state(bad_optimizer, trainer), std::runtime_error);
}

TEST_F(PpoTrainerTest, UpdateLowersTheSurrogateOnARolloutBatch) {
  const RolloutBatch batch = rollout(model, 21);
  PpoConfig config;
  config.learning_rate = 1e-3;
  config.epochs = 4;
  config.minibatches = 2;
  PpoTrainer trainer(model, small_map(), config, 1);
  const PreparedBatch p = trainer.prepare(batch);
  const PpoStats before = trainer.evaluate(p);
  // The batch came from this very model: ratio 1, nothing clipped.
  EXPECT_NEAR(before.approx_kl, 0.0, 1e-6);
  EXPECT_EQ(before.clip_fraction, 0.0);
  const PpoStats trained = trainer.optimise(p);
  const PpoStats after = trainer.evaluate(p);
  EXPECT_LT(after.policy_loss, before.policy_loss - 1e-3);
  EXPECT_LT(after.value_loss, before.value_loss);
  EXPECT_GT(after.approx_kl, 0.0);
  EXPECT_GT(trained.grad_norm, 0.0);
  EXPECT_DOUBLE_EQ(trained.learning_rate, 1e-3);
  EXPECT_EQ(trained.samples, batch.active_samples());
}

// Chunks of many small training floors (ragged: robot counts differ),
// labelled by PIBT, half of the episodes driven by it.
RolloutBatch labelled_floor_rollout(const ActorCritic& model, uint64_t seed) {
  SimConfig sim;
  sim.max_steps = 48;
  RolloutOptions o;
  o.num_envs = 4;
  o.chunk_steps = 16;
  o.seed = seed;
  o.imitation.expert = Expert::kPibt;
  o.imitation.expert_episodes = 0.5;
  o.floors = test::small_floors(8, 14, 0.03, 0.15, 8);
  RolloutWorker w(small_map(), sim, nullptr, o);
  w.set_policy(model, 1);
  RolloutBatch b;
  std::map<uint64_t, std::shared_ptr<const GridMap>> floors;
  for (int r = 0; r < 4; ++r) {
    for (const auto& c : w.collect()) {
      auto& map = floors[c.map_hash()];
      if (!map) map = std::make_shared<const GridMap>(read_floor(c.floor()));
      b.add(c, map);
    }
  }
  return b;
}

// Large, many steps: a few updates move a small policy towards the labels.
PpoConfig imitation_ppo_config() {
  PpoConfig config;
  config.learning_rate = 3e-3;
  config.epochs = 8;
  config.minibatches = 2;
  return config;
}

TEST_F(PpoTrainerTest, ImitationOnTrainingFloorsRaisesAgreementWithTheExpert) {
  const RolloutBatch batch = labelled_floor_rollout(model, 41);
  ASSERT_TRUE(batch.has_expert());
  ASSERT_GT(batch.floors().size(), 3u);
  std::set<int> counts;
  for (int j = 0; j < batch.num_transitions(); ++j) counts.insert(batch.robots_of(j));
  ASSERT_GT(counts.size(), 1u) << "the batch should mix robot counts";
  const PpoConfig config = imitation_ppo_config();
  ImitationConfig imitation;
  imitation.expert = Expert::kPibt;
  PpoTrainer trainer(model, small_map(), config, 1);
  trainer.set_imitation(imitation);
  const PreparedBatch p = trainer.prepare(batch);
  const PpoStats before = trainer.evaluate(p);
  EXPECT_GT(before.imitation_loss, 1.0) << "a fresh policy is near uniform: about log 5";
  for (int u = 0; u < 3; ++u) trainer.optimise(p);
  const PpoStats after = trainer.evaluate(p);
  EXPECT_LT(after.imitation_loss, before.imitation_loss - 0.3);
  EXPECT_GT(after.expert_agreement, before.expert_agreement + 0.15);
  EXPECT_GT(after.expert_agreement, 0.6);
}

TEST_F(PpoTrainerTest, UnderPrioritisedPlansPibtsLabelsPullWithTheirOwnWeight) {
  RolloutBatch batch = labelled_floor_rollout(model, 43);
  const PpoConfig config = imitation_ppo_config();
  ImitationConfig imitation;
  imitation.expert = Expert::kPp;
  imitation.pibt_loss_coef = 0.0;
  // The same labels, first all PIBT's (unflagged), then all a plan's.
  for (const bool planned : {false, true}) {
    std::fill(batch.expert_planned.begin(), batch.expert_planned.end(), planned ? 1 : 0);
    torch::manual_seed(21);
    ActorCritic fresh = GraphProxNet(small_config()).ptr();
    PpoTrainer trainer(fresh, small_map(), config, 1);
    trainer.set_imitation(imitation);
    const PreparedBatch p = trainer.prepare(batch);
    const PpoStats before = trainer.evaluate(p);
    for (int u = 0; u < 3; ++u) trainer.optimise(p);
    const PpoStats after = trainer.evaluate(p);
    if (planned) {
      EXPECT_GT(after.expert_agreement, before.expert_agreement + 0.15);
    } else {
      EXPECT_LT(after.expert_agreement, before.expert_agreement + 0.05)
          << "PIBT's labels weigh pibt_loss_coef = 0";
    }
  }
}

TEST_F(PpoTrainerTest, HeldRobotsLabelsPullTheirFactorHarder) {
  RolloutBatch batch = labelled_floor_rollout(model, 44);
  // Robots of even index count as held and keep the expert's labels; the
  // others are told to wait. Adam does not see a common scale, so the
  // factor shows in which of the two the policy follows.
  RolloutBatch held_only = batch;
  for (int j = 0; j < batch.num_transitions(); ++j) {
    for (int i = 0; i < batch.robots_of(j); ++i) {
      const size_t k = static_cast<size_t>(batch.robot_begin[j] + i);
      const bool held = i % 2 == 0;
      batch.held[k] = held ? 1 : 0;
      if (!held && batch.expert[k] != RolloutBatch::kNoExpert) batch.expert[k] = kWait;
      if (!held) held_only.expert[k] = RolloutBatch::kNoExpert;
    }
  }
  const PpoConfig config = imitation_ppo_config();
  double agreement[2] = {0, 0};
  for (const double factor : {1.0, 100.0}) {
    ImitationConfig imitation;
    imitation.expert = Expert::kPibt;
    imitation.held_label_factor = factor;
    torch::manual_seed(22);
    ActorCritic fresh = GraphProxNet(small_config()).ptr();
    PpoTrainer trainer(fresh, small_map(), config, 1);
    trainer.set_imitation(imitation);
    const PreparedBatch p = trainer.prepare(batch);
    for (int u = 0; u < 3; ++u) trainer.optimise(p);
    agreement[factor > 1 ? 1 : 0] = trainer.evaluate(trainer.prepare(held_only)).expert_agreement;
  }
  EXPECT_GT(agreement[1], agreement[0] + 0.3)
      << "held robots' labels should win over the others' at 100 times their weight: "
      << agreement[0] << " at 1, " << agreement[1] << " at 100";
}

TEST_F(PpoTrainerTest, WithoutAnExpertTheImitationLossIsZero) {
  const RolloutBatch batch = rollout(model, 42);
  PpoTrainer trainer(model, small_map(), PpoConfig{}, 1);
  const PpoStats s = trainer.evaluate(trainer.prepare(batch));
  EXPECT_EQ(s.imitation_loss, 0.0);
  EXPECT_EQ(s.expert_agreement, 0.0);
}

TEST_F(PpoTrainerTest, UpdateRaisesTheProbabilityOfPositiveAdvantageActions) {
  // Rewards rewritten so that moving east is the one good action: with
  // gamma = 0 the advantage is r - V(s), positive exactly for east moves.
  RolloutBatch batch = rollout(model, 25);
  for (size_t k = 0; k < batch.rewards.size(); ++k) {
    batch.rewards[k] = batch.active[k] && batch.actions[k] == kEast ? 1.0f : 0.0f;
  }
  PpoConfig config;
  config.gamma = 0.0;
  config.gae_lambda = 0.0;
  config.entropy_coef = 0.0;
  config.learning_rate = 1e-3;
  config.epochs = 4;
  config.minibatches = 2;
  PpoTrainer trainer(model, small_map(), config, 1);
  const PreparedBatch p = trainer.prepare(batch);
  const std::vector<float> lp0 = log_probs(model, batch);
  const double loss0 = trainer.evaluate(p).policy_loss;
  trainer.optimise(p);
  EXPECT_LT(trainer.evaluate(p).policy_loss, loss0);
  const std::vector<float> lp1 = log_probs(model, batch);
  double east = 0, other = 0;
  int n_east = 0, n_other = 0;
  for (size_t k = 0; k < lp0.size(); ++k) {
    if (!batch.active[k]) continue;
    if (batch.actions[k] == kEast) {
      EXPECT_GT(p.advantages[k], 0.0f);
      east += lp1[k] - lp0[k], ++n_east;
    } else if (batch.actions[k] != kWait) {
      other += lp1[k] - lp0[k], ++n_other;
    }
  }
  ASSERT_GT(n_east, 10);
  ASSERT_GT(n_other, 10);
  EXPECT_GT(east / n_east, 0.05) << "east moves (positive advantage) became more likely";
  EXPECT_LT(other / n_other, 0.0) << "other moves (negative advantage) became less likely";
}

TEST_F(PpoTrainerTest, DoneRobotsContributeNoLoss) {
  const RolloutBatch batch = rollout(model, 22);
  RolloutBatch scrambled = batch;
  int done = 0;
  for (size_t k = 0; k < batch.active.size(); ++k) {
    if (batch.active[k]) continue;
    ++done;
    scrambled.actions[k] = kSouth;
    scrambled.log_probs[k] = -7.0f;
    scrambled.rewards[k] = 100.0f;
  }
  ASSERT_GT(done, 20) << "the rollout should have robots resting on their goals";
  PpoTrainer a(model, small_map(), PpoConfig{}, 1), b(model, small_map(), PpoConfig{}, 1);
  const PreparedBatch pa = a.prepare(batch), pb = b.prepare(scrambled);
  for (size_t k = 0; k < batch.active.size(); ++k) {
    if (!batch.active[k]) {
      ASSERT_EQ(pa.advantages[k], 0.0f);
    }
  }
  EXPECT_EQ(pa.advantages, pb.advantages);
  const PpoStats sa = a.evaluate(pa), sb = b.evaluate(pb);
  EXPECT_DOUBLE_EQ(sa.policy_loss, sb.policy_loss);
  EXPECT_DOUBLE_EQ(sa.value_loss, sb.value_loss);
  EXPECT_DOUBLE_EQ(sa.entropy, sb.entropy);
  EXPECT_DOUBLE_EQ(sa.approx_kl, sb.approx_kl);
  // A done robot may only wait, so its entropy is 0; the mean is over actors only.
  EXPECT_GT(sa.entropy, 0.3);
}

TEST_F(PpoTrainerTest, LinearScheduleFollowsEnvSteps) {
  const RolloutBatch batch = rollout(model, 23);
  PpoConfig config;
  config.learning_rate = 2e-3;
  config.lr_schedule = LrSchedule::kLinear;
  config.env_step_budget = 2 * static_cast<uint64_t>(batch.num_transitions());
  config.epochs = 1;
  PpoTrainer trainer(model, small_map(), config, 1);
  EXPECT_DOUBLE_EQ(trainer.update(batch).learning_rate, 2e-3);
  EXPECT_EQ(trainer.env_steps(), static_cast<uint64_t>(batch.num_transitions()));
  EXPECT_DOUBLE_EQ(trainer.update(batch).learning_rate, 1e-3);
  for (auto& g : trainer.optimizer().param_groups()) {
    EXPECT_DOUBLE_EQ(static_cast<torch::optim::AdamOptions&>(g.options()).lr(), 1e-3);
  }
  EXPECT_DOUBLE_EQ(trainer.learning_rate(), 0.0);
}

TEST_F(PpoTrainerTest, ValueNormTakesInTheReturns) {
  const RolloutBatch batch = rollout(model, 24);
  PpoTrainer trainer(model, small_map(), PpoConfig{}, 1);
  const PreparedBatch p = trainer.prepare(batch);
  ASSERT_TRUE(trainer.value_norm().initialised());
  double sum = 0;
  int count = 0;
  for (size_t k = 0; k < p.returns.size(); ++k) {
    if (batch.active[k]) sum += p.returns[k], ++count;
  }
  EXPECT_NEAR(trainer.value_norm().mean(), sum / count, 1e-4);
  for (float r : p.returns) EXPECT_TRUE(std::isfinite(r));
}

TEST_F(PpoTrainerTest, DISABLED_Bench) {
  configure_torch_runtime(1);
  const RunSetup setup =
      load_run_config(std::string(GRAPHPROX_SOURCE_DIR) + "/configs/warehouse40-30.textproto");
  torch::manual_seed(0);
  const ActorCritic net = GraphProxNet(GraphProxConfig{}).ptr();
  RolloutWorker w(setup, 0);
  w.set_policy(net, 1);
  RolloutBatch batch(setup.robots);
  for (const auto& c : w.collect()) batch.add(c);  // K = 8 chunks of T = 64 steps
  PpoConfig config = setup.ppo;
  config.epochs = 2;  // the update's cost is linear in epochs; keep the bench short
  PpoTrainer trainer(net, setup.map, config, 1);
  using clock = std::chrono::steady_clock;
  const auto seconds = [](clock::time_point t) {
    return std::chrono::duration<double>(clock::now() - t).count();
  };
  trainer.update(batch);  // warm-up
  auto t0 = clock::now();
  const PreparedBatch p = trainer.prepare(batch);
  const double prepare_s = seconds(t0);
  t0 = clock::now();
  trainer.optimise(p);
  const double optimise_s = seconds(t0);
  const double rt = static_cast<double>(batch.num_transitions()) * setup.robots;
  const double per_update = prepare_s + optimise_s / config.epochs * setup.ppo.epochs;
  std::printf(
      "PPO update %s: %d chunks x %d steps x %d robots = %.0f robot-transitions, "
      "%d minibatches, GraphProxNet defaults, 1 thread:\n"
      "  prepare (critic on every scene, GAE) %.2f s, one epoch (fwd+bwd+Adam) %.2f s = "
      "%.0f robot-transitions/s per epoch pass;\n"
      "  a %d-epoch update %.1f s = %.0f robot-transitions/s of batch\n",
      setup.map_source.c_str(), batch.num_chunks(), setup.actor.chunk_steps, setup.robots, rt,
      config.minibatches, prepare_s, optimise_s / config.epochs, rt * config.epochs / optimise_s,
      setup.ppo.epochs, per_update, rt / per_update);
}

}  // namespace
}  // namespace gp
