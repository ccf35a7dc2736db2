// graphprox bench model: featurise + forward latency per environment step,
// forward + backward throughput on a PPO minibatch, parameters, analytic
// FLOPs, and the GFLOP/s achieved against a 3x3 convolution measured in the
// same process. Prints, asserts nothing.
//
// Timing: each figure is the median over 7 rounds of the mean time per call
// (wall clock, and process CPU time, which is less sensitive to other
// processes on a shared machine), after a warm-up. The default model is
// GraphProxConfig{} with the config's node channels.

#include "bench/bench_model.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_config.h"
#include "bench/json_output.h"
#include "bench/op_profile.h"
#include "config/run_config.h"
#include "features/featuriser.h"
#include "model/graphprox_net.h"
#include "model/torch_runtime.h"
#include "util/json_writer.h"
#include "util/stats.h"

namespace gp::bench {
namespace {

using Clock = std::chrono::steady_clock;

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timing {
  double wall_s = 0;  // per call, median over rounds
  double cpu_s = 0;
};

Timing measure(const std::function<void()>& fn, double seconds) {
  constexpr int kRounds = 7;
  for (int i = 0; i < 3; ++i) fn();
  const auto t0 = Clock::now();
  fn();
  const double one = std::max(1e-6, std::chrono::duration<double>(Clock::now() - t0).count());
  const int calls = std::max(1, static_cast<int>(seconds / kRounds / one));
  std::vector<double> wall, cpu;
  for (int r = 0; r < kRounds; ++r) {
    const auto w0 = Clock::now();
    const double c0 = process_cpu_s();
    for (int i = 0; i < calls; ++i) fn();
    cpu.push_back((process_cpu_s() - c0) / calls);
    wall.push_back(std::chrono::duration<double>(Clock::now() - w0).count() / calls);
  }
  return {median(wall), median(cpu)};
}

// Multiply-adds count 2; biases, activations, masks and the actor's gather are
// not counted. Message passing is counted on the graph's V nodes and E
// directed edges (what the sparse path computes; the dense path runs it on
// all H*W cells, see `cells`).
struct Flops {
  double encoder = 0, layers = 0, actor = 0, critic = 0;
  double total() const { return encoder + layers + actor + critic; }
};

Flops flops_per_step(const GraphProxConfig& c, double nodes, double edges, double robots) {
  const double f = c.width, hd = c.hidden, side = 2.0 * c.actor_radius + 1;
  Flops out;
  out.encoder = nodes * 2 * c.node_channels * f;
  const double per_layer = c.update == MessageUpdate::kLinear ? nodes * 2 * (2 * f * f) + edges * f
                                                              : nodes * 2 * (6 * f * f) + edges * f;
  out.layers = c.layers * per_layer;
  const double mlp_rest = hd * hd + hd;  // hidden->hidden, hidden->out (out <= 5)
  out.actor = robots * 2 * ((side * side * f + c.robot_features) * hd + hd * hd + hd * kNumActions);
  out.critic = c.critic == CriticKind::kPerRobot
                   ? robots * 2 * ((3 * f + c.robot_features) * hd + mlp_rest)
                   : 2 * (2 * f * hd + mlp_rest);
  return out;
}

struct Scenes {
  std::vector<Task> tasks;
  std::vector<SceneView> views;
};

Scenes make_scenes(const RunSetup& setup, int count) {
  Scenes s;
  s.tasks.resize(static_cast<size_t>(count));
  auto source = setup.make_tasks(setup.eval_seed);
  for (int k = 0; k < count; ++k) source->make(static_cast<uint64_t>(k), s.tasks[k]);
  for (const Task& t : s.tasks)
    s.views.push_back(SceneView{t.starts.data(), t.goals.data(), nullptr, t.num_robots()});
  return s;
}

// Times `step` on each message-passing path, in the order of the rows'
// by_path (dense, sparse, local, auto); leaves the net on auto.
void time_each_path(GraphProxNet& net, const std::function<void()>& step, double seconds,
                    Timing (&by_path)[4]) {
  const MessagePassing modes[] = {MessagePassing::kDense, MessagePassing::kSparse,
                                  MessagePassing::kLocal, MessagePassing::kAuto};
  for (int m = 0; m < 4; ++m) {
    net->set_message_passing(modes[m]);
    by_path[m] = measure(step, seconds);
  }
  net->set_message_passing(MessagePassing::kAuto);
}

// FLOPs of one forward step of `robots` robots on the featuriser's map.
double forward_flops(GraphProxNet& net, const Featuriser& featuriser, int robots) {
  const MapTensors& mt = featuriser.map_tensors();
  return flops_per_step(net->config(), mt.num_nodes, static_cast<double>(mt.num_edges), robots)
      .total();
}

// One inference case: B = 1 scene of `robots` robots per step.
struct InferRow {
  int robots = 0;
  double flops = 0;
  MessagePassing chosen = MessagePassing::kDense;
  Timing by_path[4];  // dense, sparse, local, auto
};

InferRow bench_infer(GraphProxNet& net, const RunSetup& setup, double seconds) {
  InferRow row;
  row.robots = setup.robots;
  const Scenes scenes = make_scenes(setup, 16);
  Featuriser featuriser(setup.map);
  FeatureBatch batch;
  for (const SceneView& v : scenes.views) featuriser.featurise(&v, 1, batch);  // BFS tables
  const MapTensors& mt = featuriser.map_tensors();
  row.flops = forward_flops(net, featuriser, row.robots);
  {
    featuriser.featurise(scenes.views.data(), 1, batch);
    torch::NoGradGuard no_grad;  // as timed: the local path may keep the floor
    row.chosen = net->choose_message_passing(wrap_inputs(batch, mt));
  }
  size_t k = 0;
  time_each_path(
      net,
      [&] {
        featuriser.featurise(&scenes.views[k++ % scenes.views.size()], 1, batch);
        torch::NoGradGuard no_grad;
        const ModelOutput out = net->forward(wrap_inputs(batch, mt));
        (void)out;
      },
      seconds, row.by_path);
  return row;
}

struct TrainRow {
  int envs = 0, robots = 0;
  double flops = 0;  // forward + backward, ~3x the forward
  MessagePassing chosen = MessagePassing::kDense;
  Timing by_path[4];
  OpProfile profile;  // auto path, when asked for
};

// A PPO step's loss (clipped surrogate, value error, entropy) on fixed
// actions, advantages and returns; the optimiser step is not timed.
TrainRow bench_train(GraphProxNet& net, const RunSetup& setup, int envs, double seconds,
                     bool profile) {
  TrainRow row;
  row.envs = envs;
  row.robots = setup.robots;
  const Scenes scenes = make_scenes(setup, envs);
  Featuriser featuriser(setup.map);
  FeatureBatch batch;
  featuriser.featurise(scenes.views.data(), envs, batch);
  const ModelInputs in = wrap_inputs(batch, featuriser.map_tensors());
  row.flops = 3.0 * envs * forward_flops(net, featuriser, row.robots);
  row.chosen = net->choose_message_passing(in);

  torch::manual_seed(3);
  torch::Tensor actions, old_logp;
  {
    torch::NoGradGuard no_grad;
    const ModelOutput out = net->forward(in);
    const torch::Tensor probs = torch::softmax(out.logits, -1).reshape({-1, kNumActions});
    actions = torch::multinomial(probs, 1).view({envs, row.robots, 1});
    old_logp = torch::log_softmax(out.logits, -1).gather(-1, actions).squeeze(-1);
  }
  const torch::Tensor adv = torch::randn({envs, row.robots});
  const torch::Tensor returns = torch::randn({envs, row.robots});
  const std::function<void()> step = [&] {
    net->zero_grad();
    const ModelOutput out = net->forward(in);
    const torch::Tensor logp_all = torch::log_softmax(out.logits, -1);
    const torch::Tensor logp = logp_all.gather(-1, actions).squeeze(-1);
    const torch::Tensor ratio = torch::exp(logp - old_logp);
    const torch::Tensor policy = -torch::min(ratio * adv, ratio.clamp(0.8, 1.2) * adv).mean();
    const torch::Tensor value = (out.values - returns).pow(2).mean();
    const torch::Tensor entropy = -(logp_all.exp() * logp_all).sum(-1).mean();
    (policy + 0.5 * value - 0.01 * entropy).backward();
  };
  time_each_path(net, step, seconds, row.by_path);
  if (profile) row.profile = profile_ops(step, 10);
  return row;
}

struct Ceiling {
  double conv_gflops = 0;
  bool channels_last = false;
  double gemm_gflops = 0;  // [B*V, 2F] x [2F, F], the message-passing matmul of a minibatch
};

Ceiling bench_ceiling(int envs, int64_t nodes, int width, double seconds) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(1);
  Ceiling c;
  const torch::Tensor weight = torch::randn({32, 32, 3, 3});
  const double conv_flops = 2.0 * 64 * 40 * 40 * 32 * 32 * 9;
  for (bool last : {false, true}) {
    torch::Tensor x = torch::randn({64, 32, 40, 40});
    torch::Tensor w = weight;
    if (last) {
      x = x.contiguous(torch::MemoryFormat::ChannelsLast);
      w = w.contiguous(torch::MemoryFormat::ChannelsLast);
    }
    const Timing t = measure([&] { (void)torch::conv2d(x, w, {}, 1, 1); }, seconds / 2);
    const double g = conv_flops / t.wall_s / 1e9;
    if (g > c.conv_gflops) {
      c.conv_gflops = g;
      c.channels_last = last;
    }
  }
  const torch::Tensor a = torch::randn({envs * nodes, 2 * width});
  const torch::Tensor b = torch::randn({2 * width, width});
  const Timing t = measure([&] { (void)torch::mm(a, b); }, seconds / 2);
  c.gemm_gflops = 2.0 * static_cast<double>(a.size(0)) * 2 * width * width / t.wall_s / 1e9;
  return c;
}

}  // namespace

int run_bench_model(const BenchModelArgs& a) {
  configure_torch_runtime(a.threads);

  const std::string config_path = a.config.empty() ? default_bench_config() : a.config;
  const RunSetup setup = load_run_config(config_path);
  RunSetup large = setup;
  set_robots(large, a.large_robots, "--large-robots", 0);

  Featuriser featuriser(setup.map);
  const MapTensors& mt = featuriser.map_tensors();
  GraphProxConfig config;
  config.node_channels = featuriser.num_node_channels();
  torch::manual_seed(1);
  GraphProxNet net(config);
  const int64_t params = parameter_count(*net);

  const Ceiling ceiling = bench_ceiling(a.minibatch_envs, mt.num_nodes, config.width, a.seconds);
  const InferRow infer[2] = {bench_infer(net, setup, a.seconds),
                             bench_infer(net, large, a.seconds)};
  const TrainRow train = bench_train(net, setup, a.minibatch_envs, a.seconds, a.profile);
  const Flops f30 =
      flops_per_step(config, mt.num_nodes, static_cast<double>(mt.num_edges), setup.robots);
  const double cells = static_cast<double>(mt.height) * mt.width;
  const double dense_flops = f30.total() + (f30.encoder + f30.layers) * (cells / mt.num_nodes - 1);

  std::printf(
      "graphprox bench model: %s, %s (%d cells, %d free, %lld directed edges), %d thread%s\n",
      config_path.c_str(), setup.map->name().c_str(), mt.height * mt.width, mt.num_nodes,
      static_cast<long long>(mt.num_edges), a.threads, a.threads == 1 ? "" : "s");
  std::printf("model: GraphProx %s update, K=%d, F=%d, r=%d, hidden=%d, %s critic, C=%d\n",
              to_string(config.update), config.layers, config.width, config.actor_radius,
              config.hidden, to_string(config.critic), config.node_channels);
  std::printf("parameters: %lld\n", static_cast<long long>(params));
  std::printf(
      "FLOPs per step, %d robots: %.2f M (encoder %.2f, message passing %.2f, actor %.2f, "
      "critic %.2f; dense grid path executes %.2f M)\n",
      setup.robots, f30.total() / 1e6, f30.encoder / 1e6, f30.layers / 1e6, f30.actor / 1e6,
      f30.critic / 1e6, dense_flops / 1e6);
  std::printf("FLOPs per step, %d robots: %.2f M\n", large.robots, infer[1].flops / 1e6);
  std::printf(
      "ceiling: conv 3x3 32->32, 40x40, batch 64 (%s): %.1f GFLOP/s; matmul [%lld x %d] x "
      "[%d x %d]: %.1f GFLOP/s\n",
      ceiling.channels_last ? "channels-last" : "NCHW", ceiling.conv_gflops,
      static_cast<long long>(a.minibatch_envs) * mt.num_nodes, 2 * config.width, 2 * config.width,
      config.width, ceiling.gemm_gflops);
  std::printf(
      "per call, median of 7 rounds; wall = elapsed, cpu = process CPU time (less affected by "
      "other processes); GFLOP/s and %% of the conv ceiling from wall\n");
  std::printf("%-34s %-7s %9s %9s %8s %7s | %9s %9s %9s\n", "case", "auto", "wall ms", "cpu ms",
              "GFLOP/s", "of ceil", "dense ms", "sparse ms", "local ms");
  for (const InferRow& r : infer) {
    const Timing& t = r.by_path[3];
    const std::string name = "infer " + std::to_string(r.robots) + " robots, B=1";
    std::printf("%-34s %-7s %9.3f %9.3f %8.1f %6.1f%% | %9.3f %9.3f %9.3f\n", name.c_str(),
                to_string(r.chosen), 1e3 * t.wall_s, 1e3 * t.cpu_s, r.flops / t.wall_s / 1e9,
                100 * r.flops / t.wall_s / 1e9 / ceiling.conv_gflops, 1e3 * r.by_path[0].wall_s,
                1e3 * r.by_path[1].wall_s, 1e3 * r.by_path[2].wall_s);
  }
  const Timing& tt = train.by_path[3];
  const double transitions = static_cast<double>(train.envs) * train.robots;
  const std::string train_name = "train fwd+bwd " + std::to_string(train.envs) + " envs x " +
                                 std::to_string(train.robots) + " robots";
  std::printf(
      "%-34s %-7s %9.1f %9.1f %8.1f %6.1f%% | %9.1f %9.1f %9.1f\n", train_name.c_str(),
      to_string(train.chosen), 1e3 * tt.wall_s, 1e3 * tt.cpu_s, train.flops / tt.wall_s / 1e9,
      100 * train.flops / tt.wall_s / 1e9 / ceiling.conv_gflops, 1e3 * train.by_path[0].wall_s,
      1e3 * train.by_path[1].wall_s, 1e3 * train.by_path[2].wall_s);
  std::printf(
      "train: %.0f robot-transitions/s wall (%.0f by CPU time); dense %.0f, sparse %.0f, local "
      "%.0f (wall)\n",
      transitions / tt.wall_s, transitions / tt.cpu_s, transitions / train.by_path[0].wall_s,
      transitions / train.by_path[1].wall_s, transitions / train.by_path[2].wall_s);

  if (a.profile) {
    std::printf("where a training step's time goes (%s):\n", train_name.c_str());
    print_op_profile(train.profile, 25);
  }

  if (!a.json_path.empty()) {
    JsonWriter w;
    w.begin_object().key("config").value(config_path).key("map").value(setup.map->name());
    w.key("threads").value(a.threads).key("parameters").value(static_cast<long long>(params));
    for (const InferRow& r : infer) {
      const std::string n = std::to_string(r.robots);
      w.key("flops_per_step_" + n).value(r.flops);
      w.key("infer_ms_" + n).value(1e3 * r.by_path[3].wall_s);
      w.key("infer_cpu_ms_" + n).value(1e3 * r.by_path[3].cpu_s);
      w.key("infer_ms_" + n + "_dense").value(1e3 * r.by_path[0].wall_s);
      w.key("infer_ms_" + n + "_sparse").value(1e3 * r.by_path[1].wall_s);
      w.key("infer_ms_" + n + "_local").value(1e3 * r.by_path[2].wall_s);
      w.key("infer_path_" + n).value(to_string(r.chosen));
      w.key("infer_gflops_" + n).value(r.flops / r.by_path[3].wall_s / 1e9);
    }
    w.key("train_minibatch_envs")
        .value(train.envs)
        .key("train_minibatch_robots")
        .value(train.robots);
    w.key("train_path").value(to_string(train.chosen));
    w.key("train_ms").value(1e3 * tt.wall_s);
    w.key("train_transitions_per_s").value(transitions / tt.wall_s);
    w.key("train_transitions_per_s_cpu").value(transitions / tt.cpu_s);
    w.key("train_transitions_per_s_dense").value(transitions / train.by_path[0].wall_s);
    w.key("train_transitions_per_s_sparse").value(transitions / train.by_path[1].wall_s);
    w.key("train_transitions_per_s_local").value(transitions / train.by_path[2].wall_s);
    w.key("train_gflops").value(train.flops / tt.wall_s / 1e9);
    w.key("conv_ceiling_gflops").value(ceiling.conv_gflops);
    w.key("gemm_gflops").value(ceiling.gemm_gflops);
    w.end_object();
    write_json_output(a.json_path, w.str());
  }
  return 0;
}

}  // namespace gp::bench
