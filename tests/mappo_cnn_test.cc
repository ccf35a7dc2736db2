// MappoCnn (the vanilla MAPPO CNN baseline) beyond the checks every model
// passes (actor_critic_conformance_test): config validation, the actor's
// windows (their shape; the grid around each robot and its own goal),
// locality of the actor, and make_model. DISABLED_Bench prints the inference
// and training figures (run with --gtest_also_run_disabled_tests).

#include "model/mappo_cnn.h"

#include <gtest/gtest.h>
#include <malloc.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "config/run_config.h"
#include "model/graphprox_net.h"
#include "model/make_model.h"
#include "model_test_inputs.h"

namespace gp {
namespace {

using test::Inputs;
using test::seconds_since;
using test::some_loss;
using test::warehouse;

MappoCnn make_net(const MappoCnnConfig& config, uint64_t seed) {
  torch::manual_seed(seed);
  return MappoCnn(config);
}

class MappoCnnTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

TEST_F(MappoCnnTest, ConfigIsValidated) {
  MappoCnnConfig c;
  c.channels = 0;
  EXPECT_THROW(MappoCnn{c}, std::invalid_argument);
  c = {};
  c.window_radius = 2;
  c.conv_layers = 3;  // would shrink the 5x5 window below one cell
  EXPECT_THROW(MappoCnn{c}, std::invalid_argument);
  c.conv_layers = 2;
  EXPECT_NO_THROW(MappoCnn{c});
  c.critic_conv_layers = 0;
  EXPECT_THROW(MappoCnn{c}, std::invalid_argument);
}

TEST_F(MappoCnnTest, ActorWindowShape) {
  for (const ModelSpec& spec : model_info(ModelKind::kMappoCnn).variants()) {
    const MappoCnnConfig& config = spec.mappo_cnn;
    Inputs in(warehouse(20, 20), 3, 7, 1, spec.features);
    MappoCnn net = make_net(config, 1);
    const int64_t side = 2 * config.window_radius + 1;
    EXPECT_EQ(net->actor_windows(in.tensors).sizes(),
              torch::IntArrayRef({3, 7, config.node_channels + 1, side, side}));
  }
}

// Checked cell by cell against the featuriser's grid, with positions and
// goals taken from the scenes (not from the features the model reads).
TEST_F(MappoCnnTest, ActorWindowIsTheGridAroundTheRobotPlusItsOwnGoal) {
  Inputs in(warehouse(20, 20), 2, 40, 3);
  MappoCnnConfig config;
  config.window_radius = 3;
  MappoCnn net = make_net(config, 3);
  const torch::Tensor windows = net->actor_windows(in.tensors);
  const auto win = windows.accessor<float, 5>();
  const auto node = in.tensors.node.accessor<float, 4>();
  const GridMap& map = *in.map;
  const int r = config.window_radius, c = config.node_channels;
  int goals_inside = 0, goals_outside = 0, cells_outside_map = 0;
  for (int b = 0; b < 2; ++b)
    for (int i = 0; i < 40; ++i) {
      const test::Scene& s = in.scenes[static_cast<size_t>(b)];
      const int x = map.x_of(s.positions[static_cast<size_t>(i)]);
      const int y = map.y_of(s.positions[static_cast<size_t>(i)]);
      const int gx = map.x_of(s.goals[static_cast<size_t>(i)]);
      const int gy = map.y_of(s.goals[static_cast<size_t>(i)]);
      const bool goal_inside = std::abs(gx - x) <= r && std::abs(gy - y) <= r;
      (goal_inside ? goals_inside : goals_outside)++;
      for (int wy = 0; wy <= 2 * r; ++wy)
        for (int wx = 0; wx <= 2 * r; ++wx) {
          const int cx = x - r + wx, cy = y - r + wy;
          const bool on_map = cx >= 0 && cy >= 0 && cx < map.width() && cy < map.height();
          cells_outside_map += on_map ? 0 : 1;
          for (int ch = 0; ch < c; ++ch) {
            const float expected = on_map ? node[b][ch][cy][cx] : 0.0f;
            ASSERT_EQ(win[b][i][ch][wy][wx], expected)
                << "scene " << b << " robot " << i << " channel " << ch << " at " << wx << ","
                << wy;
          }
          const float own_goal = goal_inside && cx == gx && cy == gy ? 1.0f : 0.0f;
          ASSERT_EQ(win[b][i][c][wy][wx], own_goal) << "robot " << i << " at " << wx << "," << wy;
        }
      EXPECT_EQ(win[b][i][kNodeRobot][r][r], 1.0f);  // the robot itself at the centre
    }
  EXPECT_GT(goals_inside, 0);
  EXPECT_GT(goals_outside, 0);
  EXPECT_GT(cells_outside_map, 0);
}

// A change to the grid moves the logits of exactly the robots whose window
// holds the changed cell; every value moves (the critic sees the whole grid).
TEST_F(MappoCnnTest, ActorSeesOnlyItsWindow) {
  Inputs in(warehouse(40, 40), 1, 30, 4);
  MappoCnnConfig config;
  config.window_radius = 2;
  config.conv_layers = 2;
  MappoCnn net = make_net(config, 4);
  torch::NoGradGuard no_grad;
  const ModelOutput before = net->forward(in.tensors);

  // Mark a robot's goal on a free cell next to robot 0.
  const GridMap& map = *in.map;
  const int x0 = map.x_of(in.scenes[0].positions[0]), y0 = map.y_of(in.scenes[0].positions[0]);
  int cx = -1, cy = -1;
  for (int a = 1; a < kNumActions && cx < 0; ++a) {
    const int u = map.next_table()[static_cast<size_t>(in.scenes[0].positions[0]) * kNumActions +
                                   static_cast<size_t>(a)];
    if (u >= 0) cx = map.x_of(u), cy = map.y_of(u);
  }
  ASSERT_GE(cx, 0);
  ModelInputs changed = in.tensors;
  changed.node = in.tensors.node.clone();
  changed.node[0][kNodeGoal][cy][cx] = 1.0f - changed.node[0][kNodeGoal][cy][cx].item<float>();
  const ModelOutput after = net->forward(changed);

  int sees = 0, blind = 0;
  for (int i = 0; i < 30; ++i) {
    const int x = map.x_of(in.scenes[0].positions[static_cast<size_t>(i)]);
    const int y = map.y_of(in.scenes[0].positions[static_cast<size_t>(i)]);
    const bool in_window = std::abs(cx - x) <= 2 && std::abs(cy - y) <= 2;
    const bool moved = !torch::equal(after.logits[0][i], before.logits[0][i]);
    EXPECT_EQ(moved, in_window) << "robot " << i << " at " << x << "," << y << ", cell " << cx
                                << "," << cy << " (robot 0 at " << x0 << "," << y0 << ")";
    (in_window ? sees : blind)++;
  }
  EXPECT_GT(sees, 0);
  EXPECT_GT(blind, 0);
  EXPECT_TRUE((after.values != before.values).all().item<bool>());
}

TEST_F(MappoCnnTest, MakeModelBuildsTheKindTheSpecNames) {
  ModelSpec spec;
  torch::manual_seed(1);
  EXPECT_NE(std::dynamic_pointer_cast<GraphProxNetImpl>(make_model(spec)), nullptr);
  spec.kind = ModelKind::kMappoCnn;
  spec.mappo_cnn.window_radius = 3;
  const auto mappo = std::dynamic_pointer_cast<MappoCnnImpl>(make_model(spec));
  ASSERT_NE(mappo, nullptr);
  EXPECT_EQ(mappo->config(), spec.mappo_cnn);

  spec.features.direction_channels = true;  // 13 channels, the config says 9
  EXPECT_THROW(make_model(spec), std::invalid_argument);
  spec.mappo_cnn.node_channels = node_channels_for(spec.features);
  EXPECT_NO_THROW(make_model(spec));
}

// ------------------------------------------------------------------ figures

// This thread's CPU time: on a shared machine it moves much less than wall
// time when other processes take the cores.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Wall and CPU seconds per call of f, after one warm-up call.
struct Timing {
  double wall, cpu;
};
template <class F>
Timing time_per_call(int iters, F f) {
  f();
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_seconds();
  for (int i = 0; i < iters; ++i) f();
  return {seconds_since(t0) / iters, (thread_cpu_seconds() - c0) / iters};
}

// The MAPPO model on the floor of configs/warehouse40-30.textproto beside
// that config's GraphProxNet (dense), single-threaded, as in
// GraphProxNetTest.DISABLED_Bench (mallopt: see there).
TEST_F(MappoCnnTest, DISABLED_Bench) {
  ASSERT_EQ(mallopt(M_MMAP_THRESHOLD, 32 << 20), 1);
  ASSERT_EQ(mallopt(M_TRIM_THRESHOLD, 256 << 20), 1);
  const RunSetup setup =
      load_run_config(std::string(GRAPHPROX_SOURCE_DIR) + "/configs/warehouse40-30.textproto");
  ModelSpec mappo_spec = setup.model;
  mappo_spec.kind = ModelKind::kMappoCnn;
  mappo_spec.mappo_cnn.node_channels = node_channels_for(mappo_spec.features);
  const int w = setup.map->width(), h = setup.map->height(), n = setup.robots;
  for (const ModelSpec& spec : {mappo_spec, setup.model}) {
    torch::manual_seed(1);
    const ActorCritic net = make_model(spec);
    const char* name = to_string(spec.kind);
    std::printf("%s: %lld parameters\n", name, static_cast<long long>(parameter_count(*net)));
    Inputs in(setup.map, 1, n, 1, spec.features);
    {
      torch::NoGradGuard no_grad;
      for (int i = 0; i < 20; ++i) net->forward(in.tensors);
      const Timing infer = time_per_call(300, [&] {
        in.refeaturise();
        net->forward(in.tensors);
      });
      std::printf("%s infer %dx%d, %d robots, B=1: %.3f ms per step (%.3f ms CPU)\n", name, w, h, n,
                  1e3 * infer.wall, 1e3 * infer.cpu);
    }
    Inputs mb(setup.map, 64, n, 2, spec.features);
    const Timing train = time_per_call(5, [&] {
      net->zero_grad();
      some_loss(net->forward(mb.tensors), mb.tensors.action_mask).backward();
    });
    std::printf(
        "%s train 64 envs x %d robots: %.1f ms per forward+backward (%.1f ms CPU), %.0f "
        "robot-transitions/s (%.0f per CPU second)\n",
        name, n, 1e3 * train.wall, 1e3 * train.cpu, 64 * n / train.wall, 64 * n / train.cpu);
  }
}

}  // namespace
}  // namespace gp
