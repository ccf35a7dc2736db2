// Data-parallel learner ranks on real c10d ProcessGroupGloo over a TCPStore
// on 127.0.0.1 (each rank a thread here): two ranks trained on halves of a
// batch match one learner trained on the union within 1e-5; ranks with
// unequal (even empty) batches and several minibatches keep bit-identical
// parameters; a lost rank makes the other's update fail instead of hanging;
// the rank options are checked.

#include "learner/learner_ranks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <thread>
#include <vector>

#include "learner/ppo_trainer.h"
#include "model/torch_runtime.h"
#include "test_rollouts.h"
#include "util/free_port.h"
#include "util/input_error.h"

namespace gp {
namespace {

using Chunks = std::vector<graphprox::proto::TrajectoryChunk>;

RankOptions rank_options(int rank, int world, uint16_t port, double timeout_s = 30.0) {
  RankOptions o;
  o.rank = rank;
  o.world_size = world;
  o.rendezvous = "127.0.0.1:" + std::to_string(port);
  o.timeout_s = timeout_s;
  return o;
}

// Runs body(rank) on `world` threads, each joined to the same ranks.
void on_ranks(int world, const std::function<void(LearnerRanks&)>& body) {
  const uint16_t port = free_loopback_port();
  std::vector<std::thread> threads;
  std::vector<std::string> errors(static_cast<size_t>(world));
  for (int r = 0; r < world; ++r) {
    threads.emplace_back([&, r] {
      try {
        LearnerRanks ranks(rank_options(r, world, port));
        body(ranks);
      } catch (const std::exception& e) {
        errors[static_cast<size_t>(r)] = e.what();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (int r = 0; r < world; ++r) EXPECT_EQ(errors[static_cast<size_t>(r)], "") << "rank " << r;
}

double max_difference(const ActorCritic& a, const ActorCritic& b) {
  const auto pb = b->named_parameters();
  double most = 0;
  for (const auto& p : a->named_parameters())
    most = std::max(most, (p.value() - pb[p.key()]).abs().max().item<double>());
  return most;
}

bool bit_identical(const ActorCritic& a, const ActorCritic& b) {
  const auto pb = b->named_parameters();
  for (const auto& p : a->named_parameters())
    if (!torch::equal(p.value(), pb[p.key()])) return false;
  return true;
}

class LearnerRanksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    configure_torch_runtime(1);
    torch::manual_seed(5);
    model = GraphProxNet(test::rollout_net_config()).ptr();
  }
  ActorCritic model;
};

TEST_F(LearnerRanksTest, TwoRanksMatchOneLearnerOnTheUnionBatch) {
  // Two updates; in each, rank 0 and rank 1 hold different chunks.
  const Chunks a1 = test::rollout_chunks(model, 11), b1 = test::rollout_chunks(model, 12, 1);
  const Chunks a2 = test::rollout_chunks(model, 13, 1), b2 = test::rollout_chunks(model, 14);
  PpoConfig config;
  config.learning_rate = 3e-3;
  config.epochs = 3;
  config.minibatches = 1;  // the union's minibatch is then the whole union batch
  Chunks u1 = a1, u2 = a2;
  u1.insert(u1.end(), b1.begin(), b1.end());
  u2.insert(u2.end(), b2.begin(), b2.end());

  const ActorCritic alone = test::copy_of(model);
  PpoTrainer one(alone, test::rollout_map(), config, 7);
  const PpoStats one_first = one.update(test::batch_of(u1));
  const PpoStats one_second = one.update(test::batch_of(u2));

  std::vector<ActorCritic> nets = {test::copy_of(model), test::copy_of(model)};
  std::vector<PpoStats> second(2);
  std::vector<double> means(2), stddevs(2);
  std::vector<uint64_t> steps(2);
  on_ranks(2, [&](LearnerRanks& ranks) {
    const int r = ranks.rank();
    PpoTrainer trainer(nets[r], test::rollout_map(), config, 7);
    trainer.set_reducer(&ranks);
    trainer.update(test::batch_of(r == 0 ? a1 : b1));
    second[r] = trainer.update(test::batch_of(r == 0 ? a2 : b2));
    means[r] = trainer.value_norm().mean();
    stddevs[r] = trainer.value_norm().stddev();
    steps[r] = trainer.env_steps();
  });
  EXPECT_LT(max_difference(nets[0], alone), 1e-5);
  EXPECT_GT(max_difference(model, alone), 1e-3) << "the updates should move the parameters";
  EXPECT_EQ(steps[0], one.env_steps());
  EXPECT_NEAR(means[0], one.value_norm().mean(), 1e-6);
  EXPECT_NEAR(stddevs[0], one.value_norm().stddev(), 1e-6);
  // Every rank reports the union's statistics.
  for (int r = 0; r < 2; ++r) {
    EXPECT_EQ(second[r].samples, one_second.samples);
    EXPECT_EQ(second[r].transitions, one_second.transitions);
    EXPECT_NEAR(second[r].policy_loss, one_second.policy_loss, 1e-5);
    EXPECT_NEAR(second[r].value_loss, one_second.value_loss, 1e-5);
    EXPECT_NEAR(second[r].entropy, one_second.entropy, 1e-5);
    EXPECT_NEAR(second[r].grad_norm, one_second.grad_norm, 1e-4);
  }
  EXPECT_GT(one_first.transitions, 0);
}

TEST_F(LearnerRanksTest, RanksKeepBitIdenticalParametersWithUnequalBatches) {
  const Chunks big = test::rollout_chunks(model, 21, 3), small = test::rollout_chunks(model, 22, 1);
  PpoConfig config;
  config.learning_rate = 3e-3;
  config.epochs = 2;
  config.minibatches = 4;
  std::vector<ActorCritic> nets = {test::copy_of(model), test::copy_of(model)};
  std::vector<int64_t> transitions(2);
  on_ranks(2, [&](LearnerRanks& ranks) {
    const int r = ranks.rank();
    PpoTrainer trainer(nets[r], test::rollout_map(), config, 100 + r);  // own shuffles
    trainer.set_reducer(&ranks);
    for (int u = 0; u < 3; ++u) {
      // Update 1: rank 1 has nothing at all; it still takes the same steps.
      const Chunks none;
      const Chunks& mine = r == 0 ? big : (u == 1 ? none : small);
      transitions[r] = trainer.update(test::batch_of(mine)).transitions;
    }
  });
  EXPECT_TRUE(bit_identical(nets[0], nets[1]));
  EXPECT_GT(max_difference(nets[0], model), 1e-3);
  EXPECT_EQ(transitions[0], transitions[1]);
}

TEST_F(LearnerRanksTest, NoRankWithDataMeansNoUpdate) {
  std::vector<ActorCritic> nets = {test::copy_of(model), test::copy_of(model)};
  std::vector<uint64_t> steps(2, 1);
  on_ranks(2, [&](LearnerRanks& ranks) {
    PpoTrainer trainer(nets[ranks.rank()], test::rollout_map(), PpoConfig{}, 1);
    trainer.set_reducer(&ranks);
    EXPECT_EQ(trainer.update(test::batch_of({})).transitions, 0);
    steps[ranks.rank()] = trainer.env_steps();
  });
  EXPECT_EQ(steps, std::vector<uint64_t>({0, 0}));
  EXPECT_EQ(max_difference(nets[0], model), 0.0);
}

TEST_F(LearnerRanksTest, ALostRankFailsTheOthersCollectiveInsteadOfHanging) {
  const uint16_t port = free_loopback_port();
  std::string error;
  std::thread lead([&] {
    LearnerRanks ranks(rank_options(0, 2, port, 5.0));
    double v = 1;
    ranks.sum(&v, 1);  // both ranks are here
    EXPECT_EQ(v, 2.0);
    try {
      ranks.sum(&v, 1);  // rank 1 is gone
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  {
    LearnerRanks ranks(rank_options(1, 2, port, 5.0));
    double v = 1;
    ranks.sum(&v, 1);
  }  // rank 1 leaves
  lead.join();
  EXPECT_NE(error, "");
}

TEST(RankOptionsTest, BadOptionsNameTheFlag) {
  const auto flag_of = [](const RankOptions& o) {
    try {
      check_rank_options(o);
    } catch (const InputError& e) {
      return e.file();
    }
    return std::string("accepted");
  };
  RankOptions o;
  EXPECT_EQ(flag_of(o), "accepted");
  o.world_size = 2;
  EXPECT_EQ(flag_of(o), "--rendezvous");
  o.rendezvous = "localhost";
  EXPECT_EQ(flag_of(o), "--rendezvous");
  o.rendezvous = "localhost:99999";
  EXPECT_EQ(flag_of(o), "--rendezvous");
  o.rendezvous = "localhost:29500";
  EXPECT_EQ(flag_of(o), "accepted");
  o.rank = 2;
  EXPECT_EQ(flag_of(o), "--rank");
  o.rank = 0;
  o.world_size = 0;
  EXPECT_EQ(flag_of(o), "--world-size");
  EXPECT_EQ(parse_rendezvous("10.0.0.1:4000"),
            std::make_pair(std::string("10.0.0.1"), static_cast<uint16_t>(4000)));
}

}  // namespace
}  // namespace gp
