#include "policy/learned_controller.h"

#include <torch/torch.h>

#include "features/hold_limits.h"
#include "model/model_registry.h"
#include "model/policy_source.h"
#include "util/input_error.h"

namespace gp {

LoadedPolicy load_policy(const std::string& path) {
  PolicySource source = load_policy_source(path);
  LoadedPolicy out;
  out.version = source.weights.version();
  out.kind = model_info(source.model.spec.kind).method;
  out.spec = source.model.spec;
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
  if (sampling_.reserve && !sampling_.ranked)
    throw std::invalid_argument("PolicySampling: reserve needs ranked");
  if (sampling_.ranked && !sampling_.pibt && !can_decode_ranked(policy_.spec)) {
    throw InputError(
        policy_.path, 0,
        "ranked decoding (--policy-order ranked or reserved, or the order the file "
        "records) needs a network with intent exchange (model.graphprox.intent_rounds)");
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
    featuriser_ = std::make_unique<Featuriser>(sim.map_ptr(), policy_.spec.features);
    featurised_map_ = &sim.map();
  }
  if (sampling_.pibt || policy_.spec.features.pibt_priority) {
    pibt_.set_hold_limits(hold_limits(policy_.spec.features));
    pibt_.begin_episode(sim, seed);
  }
}

torch::Tensor LearnedController::scaled(const torch::Tensor& logits) const {
  return sampling_.temperature == 1.0 ? logits : logits / sampling_.temperature;
}

int LearnedController::choose_action(const float* p, const uint8_t* legal, int banned) {
  const auto allowed = [&](int a) { return legal[a] && a != banned; };
  int choice = kWait;
  if (sampling_.mode == PolicyMode::kArgmax) {
    for (int a = 1; a < kNumActions; ++a)
      if (allowed(a) && p[a] > p[choice]) choice = a;
    return choice;
  }
  double u = rng_.uniform(), acc = 0.0;
  if (banned >= 0) {  // draw from the others, in proportion
    double rest = 0.0;
    for (int a = 0; a < kNumActions; ++a) rest += allowed(a) ? p[a] : 0.0;
    u *= rest;
  }
  for (int a = 0; a < kNumActions; ++a) {
    if (!allowed(a)) continue;
    choice = a;
    acc += p[a];
    if (u < acc) break;
  }
  return choice;
}

void LearnedController::act(const WarehouseSim& sim, uint8_t* actions) {
  if (!featuriser_) throw std::logic_error("LearnedController::act before begin_episode");
  // Where PIBT runs alongside, the features read its own tables around
  // parked robots instead of computing the same distances a second time.
  const bool pibt_runs = sampling_.pibt || policy_.spec.features.pibt_priority;
  const bool lend = pibt_runs && policy_.spec.features.route_around_parked;
  const int32_t* const* tables = lend ? pibt_.distances_around_done(sim) : nullptr;
  const float* priorities = policy_.spec.features.pibt_priority ? pibt_.priorities(sim) : nullptr;
  featuriser_->featurise(sim, batch_, tables, priorities,
                         policy_.spec.features.hold_unsafe_goals ? pibt_.held() : nullptr);
  torch::NoGradGuard no_grad;
  ModelInputs in = wrap_inputs(batch_, featuriser_->map_tensors());
  in.reserve = sampling_.reserve;
  if (sampling_.pibt) {
    const torch::Tensor probs = torch::softmax(scaled(policy_.model->forward(in).logits[0]), -1);
    pibt_.act(sim, probs.contiguous().data_ptr<float>(), actions);
    return;
  }
  if (policy_.spec.features.pibt_priority) {  // PIBT's own step, only to keep its priorities
    pibt_moves_.resize(static_cast<size_t>(sim.num_robots()));
    pibt_.act(sim, nullptr, pibt_moves_.data());
  }
  const bool joint_arrivals = policy_.spec.features.hold_joint_arrivals;
  if (joint_arrivals) pibt_.begin_arrivals(sim);
  // Robots choose in row order, so a seed gives the same moves either way.
  const uint8_t* mask = batch_.action_mask.data();
  const int32_t* next = sim.map().next_table();
  const ActionChooser choose = [&](const torch::Tensor& logits, const int64_t* rows, int64_t count,
                                   int64_t* out) {
    const torch::Tensor probs = torch::softmax(scaled(logits), -1).contiguous();
    for (int64_t k = 0; k < count; ++k) {
      const float* p = probs.data_ptr<float>() + k * kNumActions;
      const uint8_t* legal = mask + rows[k] * kNumActions;
      const int i = static_cast<int>(rows[k]);
      int a = choose_action(p, legal);
      if (joint_arrivals && a != kWait) {
        const bool arrives = next[sim.positions()[i] * kNumActions + a] == sim.goals()[i];
        if (arrives && !pibt_.arrival_fits(i)) a = choose_action(p, legal, a);
        if (a != kWait && next[sim.positions()[i] * kNumActions + a] == sim.goals()[i])
          pibt_.note_arrival(i);
      }
      out[rows[k]] = a;
    }
  };
  const torch::Tensor chosen =
      (sampling_.ranked ? decide(*policy_.model, in, choose).actions
                        : choose_all(policy_.model->forward(in).logits, choose))
          .contiguous();
  if (joint_arrivals) pibt_.end_arrivals();
  for (int i = 0, n = sim.num_robots(); i < n; ++i)
    actions[i] = static_cast<uint8_t>(chosen.data_ptr<int64_t>()[i]);
  if (sampling_.shield) shield_.apply(sim, actions);
}

}  // namespace gp
