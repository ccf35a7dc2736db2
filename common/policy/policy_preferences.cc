#include "policy/policy_preferences.h"

#include <torch/torch.h>

#include <cstring>

namespace gp {

void PolicyPreferences::operator()(const std::shared_ptr<const GridMap>& map,
                                   const std::vector<int32_t>& nodes,
                                   const std::vector<int32_t>& goals,
                                   const std::vector<uint8_t>& done,
                                   const std::vector<float>& priority, float* out) {
  if (featurised_map_ != map.get()) {
    featuriser_ = std::make_unique<Featuriser>(map, policy_.spec.features);
    featurised_map_ = map.get();
  }
  const SceneView scene{nodes.data(), goals.data(), done.data(), static_cast<int>(nodes.size()),
                        priority.data()};
  featuriser_->featurise(&scene, 1, batch_);
  torch::NoGradGuard no_grad;
  const ModelOutput result =
      policy_.model->forward(wrap_inputs(batch_, featuriser_->map_tensors()));
  const torch::Tensor probs = torch::softmax(result.logits[0], -1).contiguous();
  std::memcpy(out, probs.data_ptr<float>(), nodes.size() * kNumActions * sizeof(float));
}

std::unique_ptr<LacamPlanner> make_policy_lacam(const std::string& method, LoadedPolicy policy) {
  auto preferences = std::make_shared<PolicyPreferences>(std::move(policy));
  return std::make_unique<LacamPlanner>(
      0, /*anytime=*/false,
      [preferences](const std::shared_ptr<const GridMap>& map, const std::vector<int32_t>& nodes,
                    const std::vector<int32_t>& goals, const std::vector<uint8_t>& done,
                    const std::vector<float>& priority,
                    float* out) { (*preferences)(map, nodes, goals, done, priority, out); },
      method);
}

}  // namespace gp
