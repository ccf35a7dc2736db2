// Test helper for python_policy_test: runs episode 0 of a config with a
// policy (sampled with the episode's seed, as `graphprox eval` does) and, at
// the given steps, writes the scene (map rows, positions, goals, done) with
// what C++ makes of it: the featuriser's inputs, the network's logits and
// the argmax controller's actions. JSON on stdout.
//
//   dump_scenes --config C --policy P --steps 0,10,40 [--seed S]

#include <CLI/CLI.hpp>
#include <iostream>
#include <set>

#include "config/run_config.h"
#include "eval/evaluation.h"
#include "features/featuriser.h"
#include "policy/learned_controller.h"
#include "sim/warehouse_sim.h"
#include "util/input_error.h"
#include "util/json_writer.h"

namespace gp {
namespace {

template <typename T>
void array(JsonWriter& w, const std::string& key, const T* data, size_t n) {
  w.key(key).begin_array();
  for (size_t i = 0; i < n; ++i) w.value(static_cast<double>(data[i]));
  w.end_array();
}

std::vector<std::string> map_rows(const GridMap& m) {
  std::vector<std::string> rows(m.height(), std::string(m.width(), '@'));
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const Cell c = m.cell(x, y);
      rows[y][x] = c == Cell::kObstacle ? '@' : c == Cell::kStation ? '*' : '.';
    }
  return rows;
}

int run(const std::string& config, const std::string& policy_path, const std::set<int>& steps,
        uint64_t seed) {
  torch::set_num_threads(1);
  const RunSetup setup = load_run_config(config);
  Task task;
  setup.make_tasks(seed)->make(0, task);
  WarehouseSim sim(setup.map, setup.sim, setup.robots, seed);
  sim.reset(task, 0);
  LoadedPolicy policy = load_policy(policy_path);
  Featuriser featuriser(setup.map, policy.spec.features);
  LearnedController driver(policy.kind, load_policy(policy_path), {PolicyMode::kSample});
  LearnedController greedy(policy.kind, load_policy(policy_path), {PolicyMode::kArgmax});
  driver.begin_episode(sim, method_seed(seed, 0));
  greedy.begin_episode(sim, 0);
  const GridMap& m = *setup.map;
  const int n = sim.num_robots();
  JsonWriter w(0);
  w.begin_object();
  w.key("kind").value(policy.kind);
  w.key("map").begin_array();
  for (const std::string& row : map_rows(m)) w.value(row);
  w.end_array();
  w.key("scenes").begin_array();
  std::vector<uint8_t> actions(n), argmax(n);
  FeatureBatch batch;
  for (int t = 0; !sim.over() && t <= *steps.rbegin(); ++t) {
    if (steps.count(t)) {
      featuriser.featurise(sim, batch);
      torch::NoGradGuard no_grad;
      const ModelOutput out = policy.model->forward(wrap_inputs(batch, featuriser.map_tensors()));
      const torch::Tensor logits = out.logits.contiguous();
      greedy.act(sim, argmax.data());
      w.begin_object();
      w.key("step").value(t);
      w.key("positions").begin_array();
      for (int i = 0; i < n; ++i)
        w.begin_array()
            .value(m.x_of(sim.positions()[i]))
            .value(m.y_of(sim.positions()[i]))
            .end_array();
      w.end_array();
      w.key("goals").begin_array();
      for (int i = 0; i < n; ++i)
        w.begin_array().value(m.x_of(sim.goals()[i])).value(m.y_of(sim.goals()[i])).end_array();
      w.end_array();
      array(w, "done", sim.done(), n);
      array(w, "node", batch.node.data(), batch.node.size());
      array(w, "robot", batch.robot.data(), batch.robot.size());
      array(w, "robot_cell", batch.robot_cell.data(), batch.robot_cell.size());
      array(w, "action_mask", batch.action_mask.data(), batch.action_mask.size());
      array(w, "logits", logits.data_ptr<float>(), static_cast<size_t>(logits.numel()));
      array(w, "actions", argmax.data(), argmax.size());
      w.end_object();
    }
    driver.act(sim, actions.data());
    sim.step(actions.data());
  }
  w.end_array();
  w.end_object();
  std::cout << w.str() << "\n";
  return 0;
}

}  // namespace
}  // namespace gp

int main(int argc, char** argv) {
  CLI::App app("Dumps scenes of an episode with the C++ features and actions, as JSON");
  std::string config, policy;
  std::vector<int> steps;
  uint64_t seed = 1;
  app.add_option("--config", config)->required();
  app.add_option("--policy", policy)->required();
  app.add_option("--steps", steps)->required()->delimiter(',');
  app.add_option("--seed", seed);
  CLI11_PARSE(app, argc, argv);
  try {
    return gp::run(config, policy, std::set<int>(steps.begin(), steps.end()), seed);
  } catch (const gp::InputError& e) {
    std::cerr << e.what() << "\n";
    return gp::kExitBadInput;
  }
}
