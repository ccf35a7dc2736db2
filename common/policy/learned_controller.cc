#include "policy/learned_controller.h"

#include <torch/torch.h>

#include "model/model_registry.h"
#include "model/policy_source.h"
#include "util/input_error.h"

namespace gp {

LoadedPolicy load_policy(const std::string& path) {
  PolicySource source = load_policy_source(path);
  LoadedPolicy out;
  out.version = source.weights.version();
  out.kind = model_info(source.model.spec.kind).method;
  out.features = source.model.spec.features;
  out.model = source.model.net;
  out.decoding = source.decoding;
  out.path = path;
  return out;
}

LearnedController::LearnedController(const std::string& method, const std::string& policy_path,
                                     PolicySampling sampling)
    : LearnedController(method, load_policy(policy_path), sampling) {}

LearnedController::LearnedController(const std::string& method, LoadedPolicy policy,
                                     PolicySampling sampling)
    : name_(method), sampling_(sampling), policy_(std::move(policy)) {
  if (!(sampling_.temperature > 0.0)) {
    throw InputError("--policy-temperature", 0,
                     "must be above 0, got " + std::to_string(sampling_.temperature));
  }
  // "graphprox+shield" runs a graphprox policy.
  if (policy_.kind != method.substr(0, method.find('+'))) {
    throw InputError(policy_.path, 0,
                     "holds a " + policy_.kind + " policy, not one for --method " + method);
  }
}

void LearnedController::begin_episode(const WarehouseSim& sim, uint64_t seed) {
  rng_.reseed(seed);
  if (featurised_map_ != &sim.map()) {
    featuriser_ = std::make_unique<Featuriser>(sim.map_ptr(), policy_.features);
    featurised_map_ = &sim.map();
  }
  if (sampling_.pibt || policy_.features.pibt_priority) {
    pibt_.set_hold_limits({policy_.features.hold_patience, policy_.features.hold_protected_stall});
    pibt_.begin_episode(sim, seed);
  }
}

void LearnedController::act(const WarehouseSim& sim, uint8_t* actions) {
  if (!featuriser_) throw std::logic_error("LearnedController::act before begin_episode");
  // Where PIBT runs alongside, the features read its own tables around
  // parked robots instead of computing the same distances a second time.
  const bool pibt_runs = sampling_.pibt || policy_.features.pibt_priority;
  const bool lend = pibt_runs && policy_.features.route_around_parked;
  const int32_t* const* tables = lend ? pibt_.distances_around_done(sim) : nullptr;
  const float* priorities = policy_.features.pibt_priority ? pibt_.priorities(sim) : nullptr;
  featuriser_->featurise(sim, batch_, tables, priorities,
                         policy_.features.hold_unsafe_goals ? pibt_.held() : nullptr);
  torch::NoGradGuard no_grad;
  const ModelOutput out = policy_.model->forward(wrap_inputs(batch_, featuriser_->map_tensors()));
  const torch::Tensor logits =
      sampling_.temperature == 1.0 ? out.logits[0] : out.logits[0] / sampling_.temperature;
  const torch::Tensor probs = torch::softmax(logits, -1).contiguous();
  const float* p = probs.data_ptr<float>();
  if (sampling_.pibt) {
    pibt_.act(sim, p, actions);
    return;
  }
  if (policy_.features.pibt_priority) {  // PIBT's own step, only to keep its priorities
    pibt_moves_.resize(static_cast<size_t>(sim.num_robots()));
    pibt_.act(sim, nullptr, pibt_moves_.data());
  }
  const uint8_t* mask = batch_.action_mask.data();
  for (int i = 0, n = sim.num_robots(); i < n; ++i) {
    const float* row = p + i * kNumActions;
    const uint8_t* legal = mask + i * kNumActions;
    int choice = kWait;
    if (sampling_.mode == PolicyMode::kArgmax) {
      for (int a = 1; a < kNumActions; ++a)
        if (legal[a] && row[a] > row[choice]) choice = a;
    } else {
      double u = rng_.uniform(), acc = 0.0;
      for (int a = 0; a < kNumActions; ++a) {
        if (!legal[a]) continue;
        choice = a;
        acc += row[a];
        if (u < acc) break;
      }
    }
    actions[i] = static_cast<uint8_t>(choice);
  }
  if (sampling_.shield) shield_.apply(sim, actions);
}

}  // namespace gp
