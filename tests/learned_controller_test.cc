// An exported policy driving episodes: never an illegal action, seeded
// sampling replays, argmax is deterministic, and the wrong kind is refused.

#include "policy/learned_controller.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "eval/evaluation.h"
#include "features/featuriser.h"
#include "model/graphprox_net.h"
#include "model/mappo_cnn.h"
#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "planners/plan_validator.h"
#include "policy/policy_preferences.h"
#include "test_maps.h"
#include "test_support.h"
#include "warehouse/tasks.h"

namespace gp {
namespace {

class LearnedControllerTest : public test::TempDirTest {
 protected:
  void SetUp() override {
    test::TempDirTest::SetUp();
    torch::set_num_threads(1);
    map_ = test::map_from_rows({"........", ".@@.@@..", "........", ".@@.@@..", "........"});
    Featuriser featuriser(map_);
    policy_ = path("policy.pt");
    save_graphprox(featuriser, 3, {policy_});
    FeatureBatch batch;
    const ModelInputs inputs = probe_inputs(featuriser, batch);

    // A small MAPPO CNN with the same large-weight policy head.
    MappoCnnConfig mappo_config;
    mappo_config.node_channels = featuriser.num_node_channels();
    mappo_config.window_radius = 2;
    mappo_config.channels = 8;
    mappo_config.critic_conv_layers = 2;
    mappo_config.hidden = 16;
    MappoCnn mappo(mappo_config);
    {
      torch::NoGradGuard no_grad;
      for (auto& p : mappo->named_parameters())
        if (p.key().rfind("actor.4", 0) == 0) p.value().normal_(0.0, 3.0);
    }
    mappo_policy_ = path("mappo.pt");
    ModelSpec mappo_spec;
    mappo_spec.kind = ModelKind::kMappoCnn;
    mappo_spec.mappo_cnn = mappo_config;
    save_policy_file(mappo_policy_, to_weights(*mappo, mappo_spec, 6), make_probe(*mappo, inputs));
  }

  // Inputs of a 2-robot scene for the probes.
  static ModelInputs probe_inputs(Featuriser& featuriser, FeatureBatch& batch) {
    const std::vector<int32_t> pos = {0, 7}, goal = {10, 20};
    const std::vector<float> priority = {1.5f, 2.25f};
    const SceneView scene{pos.data(), goal.data(), nullptr, 2, priority.data()};
    featuriser.featurise(&scene, 1, batch);
    return wrap_inputs(batch, featuriser.map_tensors());
  }

  // A small GraphProx net reading `featuriser`'s features, saved to each of
  // `paths`; with FeatureSpec::priority, the second path reads PIBT's
  // priorities (pibt_priority), and the third also holds robots back from
  // unsafe goals (hold_unsafe_goals). Its policy head has large weights, so argmax
  // and sampling differ and illegal moves would be attractive if the mask
  // did not hold.
  static void save_graphprox(Featuriser& featuriser, uint64_t seed,
                             const std::vector<std::string>& paths) {
    GraphProxConfig config;
    config.node_channels = featuriser.num_node_channels();
    config.robot_features = featuriser.num_robot_features();
    config.layers = 2;
    config.width = 8;
    torch::manual_seed(seed);
    GraphProxNet net(config);
    {
      torch::NoGradGuard no_grad;
      for (auto& p : net->named_parameters())
        if (p.key().rfind("actor.4", 0) == 0) p.value().normal_(0.0, 3.0);
    }
    FeatureBatch batch;
    const PolicyProbe probe = make_probe(*net, probe_inputs(featuriser, batch));
    ModelSpec spec;
    spec.graphprox = config;
    spec.features = featuriser.spec();
    for (size_t k = 0; k < paths.size(); ++k) {
      spec.features.pibt_priority = k > 0;
      spec.features.hold_unsafe_goals = k > 1;
      save_policy_file(paths[k], to_weights(*net, spec, 5), probe);
    }
  }

  // Runs one episode of `robots` robots and returns its metrics and actions.
  EpisodeMetrics episode(Controller& c, uint64_t seed, std::vector<uint8_t>* trace = nullptr) {
    SimConfig sim_config;
    sim_config.max_steps = 60;
    WarehouseSim sim(map_, sim_config, 4, seed);
    RandomTaskSource tasks(map_, 4, seed);
    Task task;
    tasks.make(0, task);
    sim.reset(task);
    c.begin_episode(sim, seed);
    std::vector<uint8_t> actions(4);
    while (!sim.over()) {
      c.act(sim, actions.data());
      if (trace) trace->insert(trace->end(), actions.begin(), actions.end());
      sim.step(actions.data());
    }
    return sim.metrics();
  }

  // Episodes of seeds 0..4 under `c`, each run twice (it must replay them
  // and never take an illegal move), and how many differ from `other`'s.
  int replays_unlike(Controller& c, Controller& other) {
    int differ = 0;
    for (uint64_t seed = 0; seed < 5; ++seed) {
      std::vector<uint8_t> a, again, b;
      EXPECT_EQ(episode(c, seed, &a).illegal_actions, 0) << "seed " << seed;
      episode(c, seed, &again);
      episode(other, seed, &b);
      EXPECT_EQ(a, again) << "seed " << seed;
      differ += a != b;
    }
    return differ;
  }

  std::shared_ptr<const GridMap> map_;
  std::string policy_;
  std::string mappo_policy_;
};

TEST_F(LearnedControllerTest, NeverTakesAnIllegalAction) {
  for (PolicyMode mode : {PolicyMode::kSample, PolicyMode::kArgmax}) {
    LearnedController c("graphprox", policy_, {mode});
    for (uint64_t seed = 0; seed < 5; ++seed) EXPECT_EQ(episode(c, seed).illegal_actions, 0);
  }
}

TEST_F(LearnedControllerTest, MappoPolicyNeverTakesAnIllegalAction) {
  for (PolicyMode mode : {PolicyMode::kSample, PolicyMode::kArgmax}) {
    LearnedController c("mappo", mappo_policy_, {mode});
    for (uint64_t seed = 0; seed < 5; ++seed) EXPECT_EQ(episode(c, seed).illegal_actions, 0);
  }
}

TEST_F(LearnedControllerTest, SamplingReplaysFromTheSeedAndDiffersAcrossSeeds) {
  LearnedController c("graphprox", policy_, {PolicyMode::kSample});
  std::vector<uint8_t> a, b, other;
  episode(c, 11, &a);
  episode(c, 11, &b);
  episode(c, 12, &other);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, other);
}

TEST_F(LearnedControllerTest, ArgmaxIsDeterministic) {
  LearnedController c("graphprox", policy_, {PolicyMode::kArgmax});
  std::vector<uint8_t> a, b;
  episode(c, 11, &a);
  episode(c, 11, &b);
  EXPECT_EQ(a, b);
}

TEST_F(LearnedControllerTest, ASharpTemperatureSamplesTheArgmaxAndAFlatOneDoesNot) {
  LearnedController argmax("graphprox", policy_, {PolicyMode::kArgmax});
  LearnedController sharp("graphprox", policy_, {PolicyMode::kSample, 1e-4});
  LearnedController flat("graphprox", policy_, {PolicyMode::kSample, 100.0});
  std::vector<uint8_t> a, s, f;
  episode(argmax, 11, &a);
  episode(sharp, 11, &s);
  episode(flat, 11, &f);
  EXPECT_EQ(a, s);
  EXPECT_NE(a, f);
  test::expect_input_error([&] {
    LearnedController("graphprox", policy_, {PolicyMode::kSample, 0.0});
  });
}

TEST_F(LearnedControllerTest, TheShieldedPolicyNeverCollides) {
  LearnedController plain("graphprox", policy_, {PolicyMode::kSample});
  LearnedController shielded("graphprox+shield", policy_, {PolicyMode::kSample, 1.0, true});
  EXPECT_EQ(shielded.name(), "graphprox+shield");
  int64_t plain_collisions = 0;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    plain_collisions += episode(plain, seed).collisions();
    EXPECT_EQ(episode(shielded, seed).collisions(), 0) << seed;
  }
  EXPECT_GT(plain_collisions, 0);  // without it, this policy does collide
}

TEST_F(LearnedControllerTest, ThePibtGuidedPolicyNeverCollidesAndEveryRobotArrives) {
  PolicySampling guided{PolicyMode::kSample};
  guided.pibt = true;
  for (const char* method : {"graphprox+pibt", "mappo+pibt"}) {
    LearnedController c(method, std::string(method) == "mappo+pibt" ? mappo_policy_ : policy_,
                        guided);
    EXPECT_EQ(c.name(), method);
    for (uint64_t seed = 0; seed < 5; ++seed) {
      const EpisodeMetrics m = episode(c, seed);
      EXPECT_EQ(m.collisions(), 0) << method << " seed " << seed;
      EXPECT_EQ(m.illegal_actions, 0) << method << " seed " << seed;
      EXPECT_TRUE(m.all_arrived()) << method << " seed " << seed;
    }
  }
}

TEST_F(LearnedControllerTest, APolicyReadingPibtsPrioritiesGetsThemUnderEveryDecoding) {
  // One network saved twice, reading the simulator's priorities and PIBT's
  // (FeatureSpec::pibt_priority). The inputs differ (PIBT counts the step
  // being planned, and holds robots at 0), so the argmax runs differ; each
  // replays, and under PIBT it still never collides.
  FeatureSpec features;
  features.priority = true;
  Featuriser featuriser(map_, features);
  save_graphprox(featuriser, 5, {path("sim.pt"), path("pibt.pt")});

  LearnedController sim_order("graphprox", path("sim.pt"), {PolicyMode::kArgmax});
  LearnedController pibt_order("graphprox", path("pibt.pt"), {PolicyMode::kArgmax});
  EXPECT_GT(replays_unlike(pibt_order, sim_order), 0);
  PolicySampling guided{PolicyMode::kSample};
  guided.pibt = true;
  LearnedController pibt_guided("graphprox+pibt", path("pibt.pt"), guided);
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const EpisodeMetrics m = episode(pibt_guided, seed);
    EXPECT_EQ(m.collisions(), 0) << "seed " << seed;
    EXPECT_TRUE(m.all_arrived()) << "seed " << seed;
  }
}

TEST_F(LearnedControllerTest, AHeldRobotDoesNotParkWhereItWouldWallAnotherOff) {
  // "...@..."  Robot 0 starts at (2, 2), beside its goal (3, 2), the only
  // "...@..."  way between the two halves; robot 1 starts at (5, 0) and must
  // "......."  get past it to its goal (0, 0). Parking there would wall it off,
  // so PIBT's goal rule holds robot 0 back. Sampling nearly uniformly, the
  // policy without the hold steps onto the goal in some episodes; with it,
  // never while robot 1 is still on the far side.
  const auto map = test::map_from_rows({"...@...", "...@...", "......."});
  FeatureSpec features;
  features.priority = true;
  Featuriser featuriser(map_, features);  // the probe's floor; the network reads any
  save_graphprox(featuriser, 7, {path("sim.pt"), path("pibt.pt"), path("hold.pt")});
  const Task task{{map->node_at(2, 2), map->node_at(5, 0)},
                  {map->node_at(3, 2), map->node_at(0, 0)}};
  PolicySampling flat{PolicyMode::kSample};
  flat.temperature = 100.0;
  const auto parks_too_early = [&](const std::string& file, uint64_t seed) {
    LearnedController c("graphprox", file, flat);
    SimConfig config;
    config.max_steps = 40;
    WarehouseSim sim(map, config, 2, seed);
    sim.reset(task);
    c.begin_episode(sim, seed);
    std::vector<uint8_t> actions(2);
    while (!sim.over()) {
      c.act(sim, actions.data());
      const bool arrives =
          !sim.done()[0] && map->next(sim.positions()[0], actions[0]) == task.goals[0];
      if (arrives && map->x_of(sim.positions()[1]) > 3) return true;
      sim.step(actions.data());
    }
    return false;
  };
  int plain = 0;
  for (uint64_t seed = 0; seed < 30; ++seed) {
    plain += parks_too_early(path("pibt.pt"), seed);
    EXPECT_FALSE(parks_too_early(path("hold.pt"), seed)) << "seed " << seed;
  }
  EXPECT_GT(plain, 0);
}

TEST_F(LearnedControllerTest, RobotsArrivingTogetherDoNotWallAnotherOff) {
  // "....."  Robots 0 and 1 start at (3, 0) and (3, 1), beside goals that
  // "....."  close column 2 between them; robot 2 starts at (0, 0) and must
  // cross it to (4, 0). Either arrival alone is safe, so the goal rule holds
  // neither back, and sampling nearly uniformly both sometimes arrive in the
  // same step. With hold_joint_arrivals the second to choose never does.
  const auto map = test::map_from_rows({".....", "....."});
  FeatureSpec features;
  features.priority = true;
  Featuriser featuriser(map_, features);
  save_graphprox(featuriser, 7, {path("sim.pt"), path("pibt.pt"), path("hold.pt")});
  const Task task = test::task_of(*map, {{3, 0, 2, 0}, {3, 1, 2, 1}, {0, 0, 4, 0}});
  PolicySampling flat{PolicyMode::kSample};
  flat.temperature = 100.0;
  const auto walls_off = [&](bool joint, uint64_t seed) {
    LoadedPolicy policy = load_policy(path("hold.pt"));
    policy.spec.features.hold_joint_arrivals = joint;
    LearnedController c("graphprox", std::move(policy), flat);
    SimConfig config;
    config.max_steps = 20;
    WarehouseSim sim(map, config, 3, seed);
    sim.reset(task);
    c.begin_episode(sim, seed);
    std::vector<uint8_t> actions(3);
    while (!sim.over()) {
      c.act(sim, actions.data());
      sim.step(actions.data());
      if (sim.done()[0] && sim.done()[1] && map->x_of(sim.positions()[2]) < 2) return true;
    }
    EXPECT_EQ(sim.metrics().illegal_actions, 0);
    return false;
  };
  int plain = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    plain += walls_off(false, seed);
    EXPECT_FALSE(walls_off(true, seed)) << "seed " << seed;
  }
  EXPECT_GT(plain, 0);
}

TEST_F(LearnedControllerTest, LacamOverThePolicyPlansEveryEpisodeUnderBothRules) {
  for (const GoalRule rule : {GoalRule::kStay, GoalRule::kStandard}) {
    for (uint64_t seed = 0; seed < 4; ++seed) {
      RandomTaskSource tasks(map_, 6, seed);
      Task task;
      tasks.make(0, task);
      PlannerLimits limits;
      limits.time_limit_s = 30;
      limits.goal_rule = rule;
      auto planner = make_policy_lacam("graphprox+lacam", load_policy(policy_));
      EXPECT_EQ(planner->name(), "graphprox+lacam");
      const PlanResult r = planner->solve(map_, task, limits);
      ASSERT_TRUE(r.solved) << to_string(rule) << " seed " << seed << ": " << r.message;
      const PlanCheck check = validate_plan(*map_, task, r.plan, true, rule);
      EXPECT_TRUE(check.ok) << check.error;
    }
  }
}

// Ranked decoding: robots choose in PIBT's order through the network's
// intent round. It replays from the seed, never takes an illegal move,
// differs from choosing at once, and needs a network with intent exchange.
TEST_F(LearnedControllerTest, RankedDecodingReplaysAndNeedsIntentExchange) {
  FeatureSpec features;
  features.priority = true;
  Featuriser featuriser(map_, features);
  GraphProxConfig config;
  config.node_channels = featuriser.num_node_channels();
  config.robot_features = featuriser.num_robot_features();
  config.layers = 2;
  config.width = 8;
  config.intent_rounds = 1;
  torch::manual_seed(9);
  GraphProxNet net(config);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : net->named_parameters())
      if (p.key().rfind("actor.4", 0) == 0 || p.key().rfind("intent.4", 0) == 0)
        p.value().normal_(0.0, 3.0);
  }
  FeatureBatch batch;
  ModelSpec spec;
  spec.graphprox = config;
  spec.features = features;
  save_policy_file(path("intents.pt"), to_weights(*net, spec, 5),
                   make_probe(*net, probe_inputs(featuriser, batch)));
  for (const PolicyMode mode : {PolicyMode::kSample, PolicyMode::kArgmax}) {
    PolicySampling ranked{mode};
    ranked.ranked = true;
    LearnedController r("graphprox", path("intents.pt"), ranked);
    LearnedController at_once("graphprox", path("intents.pt"), {mode});
    EXPECT_GT(replays_unlike(r, at_once), 0);
  }
  // Reserved: the same order, and fewer collisions than ranked alone, which
  // draws moves onto the cells robots above it chose.
  PolicySampling ranked{PolicyMode::kSample};
  ranked.ranked = true;
  PolicySampling reserved = ranked;
  reserved.reserve = true;
  LearnedController r("graphprox", path("intents.pt"), ranked);
  LearnedController res("graphprox", path("intents.pt"), reserved);
  replays_unlike(res, r);
  int64_t ranked_collisions = 0, reserved_collisions = 0;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    ranked_collisions += episode(r, seed).collisions();
    reserved_collisions += episode(res, seed).collisions();
  }
  EXPECT_GT(ranked_collisions, 0) << "the case is not covered";
  EXPECT_LT(reserved_collisions, ranked_collisions);
  PolicySampling unranked{PolicyMode::kSample};
  unranked.reserve = true;
  EXPECT_THROW(LearnedController("graphprox", path("intents.pt"), unranked), std::invalid_argument);
  const InputError e =
      test::expect_input_error([&] { LearnedController("graphprox", policy_, ranked); });
  EXPECT_EQ(e.file(), policy_);
  EXPECT_NE(e.reason().find("intent exchange"), std::string::npos) << e.what();
}

TEST_F(LearnedControllerTest, RefusesAPolicyOfAnotherKind) {
  const InputError e =
      test::expect_input_error([&] { LearnedController("mappo", policy_, {PolicyMode::kSample}); });
  EXPECT_EQ(e.file(), policy_);
  const InputError m = test::expect_input_error(
      [&] { LearnedController("graphprox", mappo_policy_, {PolicyMode::kSample}); });
  EXPECT_EQ(m.file(), mappo_policy_);
  EXPECT_NE(m.reason().find("mappo policy"), std::string::npos) << m.what();
}

}  // namespace
}  // namespace gp
