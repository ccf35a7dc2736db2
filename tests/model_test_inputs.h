#pragma once
// Shared by the model tests: generated warehouses, random featurised scenes
// wrapped as model inputs, and a loss that reaches every output.

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "features/featuriser.h"
#include "model/actor_critic.h"
#include "warehouse/warehouse_generator.h"

namespace gp::test {

inline std::shared_ptr<const GridMap> warehouse(int width, int height) {
  WarehouseSpec spec;
  spec.width = width;
  spec.height = height;
  return std::make_shared<const GridMap>(generate_warehouse(spec));
}

struct Scene {
  std::vector<int32_t> positions, goals;
  std::vector<uint8_t> done;
  std::vector<float> priority;  // read with FeatureSpec::priority
  SceneView view() const {
    return SceneView{positions.data(), goals.data(), done.data(),
                     static_cast<int>(positions.size()), priority.data()};
  }
};

// Robots on distinct random nodes with random goals; about one in eight done
// (resting on its goal).
inline Scene random_scene(const GridMap& map, int robots, std::mt19937& rng) {
  std::vector<int32_t> nodes(static_cast<size_t>(map.num_nodes()));
  std::iota(nodes.begin(), nodes.end(), 0);
  std::shuffle(nodes.begin(), nodes.end(), rng);
  std::uniform_int_distribution<int32_t> node(0, map.num_nodes() - 1);
  Scene s;
  for (int i = 0; i < robots; ++i) {
    const int32_t pos = nodes[static_cast<size_t>(i)];
    const bool done = rng() % 8 == 0;
    s.positions.push_back(pos);
    s.goals.push_back(done ? pos : node(rng));
    s.done.push_back(static_cast<uint8_t>(done));
    // From the robot's own nodes (no draw: the scenes stay what they were).
    s.priority.push_back(done ? 0.0f
                              : static_cast<float>((pos * 37) % 50) +
                                    static_cast<float>(s.goals.back() % 97) / 97.0f);
  }
  return s;
}

// A featurised batch of random scenes and the tensors over it. Not copyable
// (the tensors alias the batch).
struct Inputs {
  Inputs(std::shared_ptr<const GridMap> m, int envs, int robots, uint32_t seed,
         FeatureSpec spec = {})
      : map(std::move(m)), featuriser(map, spec) {
    std::mt19937 rng(seed);
    for (int b = 0; b < envs; ++b) scenes.push_back(random_scene(*map, robots, rng));
    refeaturise();
  }
  // The scenes of `other` with robot i renumbered as robot perm[i] of `other`.
  Inputs(const Inputs& other, const std::vector<int64_t>& perm)
      : map(other.map), featuriser(map, other.featuriser.spec()), scenes(other.scenes) {
    for (size_t b = 0; b < scenes.size(); ++b)
      for (size_t i = 0; i < perm.size(); ++i) {
        const auto j = static_cast<size_t>(perm[i]);
        scenes[b].positions[i] = other.scenes[b].positions[j];
        scenes[b].goals[i] = other.scenes[b].goals[j];
        scenes[b].done[i] = other.scenes[b].done[j];
        scenes[b].priority[i] = other.scenes[b].priority[j];
      }
    refeaturise();
  }
  Inputs(const Inputs&) = delete;
  Inputs& operator=(const Inputs&) = delete;

  void refeaturise() {
    std::vector<SceneView> views;
    for (const auto& s : scenes) views.push_back(s.view());
    featuriser.featurise(views.data(), static_cast<int>(views.size()), batch);
    tensors = wrap_inputs(batch, featuriser.map_tensors());
  }
  std::shared_ptr<const GridMap> map;
  Featuriser featuriser;
  std::vector<Scene> scenes;
  FeatureBatch batch;
  ModelInputs tensors;
};

// A random permutation of 0..n-1.
inline std::vector<int64_t> random_permutation(int n, uint32_t seed) {
  std::vector<int64_t> perm(static_cast<size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  return perm;
}

// A loss that reaches every output: a random combination of the legal logits
// and of the values, averaged over robots as PPO's losses are.
inline torch::Tensor some_loss(const ModelOutput& out, const torch::Tensor& mask) {
  torch::manual_seed(99);
  const torch::Tensor legal = mask.to(torch::kFloat32);
  const torch::Tensor wl = torch::randn(out.logits.sizes()) * legal;
  const torch::Tensor wv = torch::randn(out.values.sizes());
  return ((out.logits * wl).sum() + (out.values * wv).sum() + out.values.pow(2).sum()) /
         static_cast<double>(out.values.numel());
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace gp::test
