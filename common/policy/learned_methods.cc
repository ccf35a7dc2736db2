#include "policy/learned_methods.h"

#include <spdlog/spdlog.h>

#include "policy/learned_controller.h"

namespace gp {
namespace {

// The decoding a request leaves unset comes from the policy file's recorded
// decoding, else sample at temperature 1 (the decoding PPO trains with;
// argmax deadlocks head-on, RESULTS.md).
std::unique_ptr<Controller> make_learned(const MethodRequest& q, bool shield) {
  LoadedPolicy policy = load_policy(q.policy_path);
  const PolicyDecoding recorded = policy.decoding.value_or(PolicyDecoding{});
  PolicySampling sampling;
  sampling.mode = q.decoding.mode.value_or(recorded.mode == "argmax" ? PolicyMode::kArgmax
                                                                     : PolicyMode::kSample);
  sampling.temperature = q.decoding.temperature.value_or(recorded.temperature);
  sampling.shield = shield;
  spdlog::info("{}: {} decoding{} ({})", q.method,
               sampling.mode == PolicyMode::kArgmax ? "argmax" : "sample",
               sampling.mode == PolicyMode::kArgmax
                   ? ""
                   : fmt::format(" at temperature {}", sampling.temperature),
               q.decoding.mode   ? "--policy-mode"
               : policy.decoding ? "recorded in the policy file"
                                 : "the default");
  return std::make_unique<LearnedController>(q.method, std::move(policy), sampling);
}

std::unique_ptr<Controller> plain(const MethodRequest& q) { return make_learned(q, false); }
std::unique_ptr<Controller> shielded(const MethodRequest& q) { return make_learned(q, true); }

}  // namespace

// Each line: name, description, collision_free, plans_ahead, policy_kind, factory
// (eval/method_registry.h).
void register_learned_methods(MethodRegistry& r) {
  r.add({"graphprox", "an exported GraphProx GNN policy", false, false, "graphprox", plain});
  r.add({"mappo", "an exported MAPPO CNN baseline policy", false, false, "mappo", plain});
  r.add({"graphprox+shield", "a GraphProx policy behind the conflict shield", true, false,
         "graphprox", shielded});
  r.add({"mappo+shield", "a MAPPO CNN policy behind the conflict shield", true, false, "mappo",
         shielded});
}

}  // namespace gp
