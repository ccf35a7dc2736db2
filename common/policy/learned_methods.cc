#include "policy/learned_methods.h"

#include <spdlog/spdlog.h>

#include "eval/planner_controller.h"
#include "policy/learned_controller.h"
#include "policy/policy_preferences.h"
#include "util/input_error.h"

namespace gp {
namespace {

// The decoding a request leaves unset comes from the policy file's recorded
// decoding, else sample at temperature 1 (the decoding PPO trains with;
// argmax deadlocks head-on, RESULTS.md).
enum class Guard { kNone, kShield, kPibt };

std::unique_ptr<Controller> make_learned(const MethodRequest& q, Guard guard) {
  LoadedPolicy policy = load_policy(q.policy_path);
  const PolicyDecoding recorded = policy.decoding.value_or(PolicyDecoding{});
  PolicySampling sampling;
  sampling.mode = q.decoding.mode.value_or(recorded.mode == "argmax" ? PolicyMode::kArgmax
                                                                     : PolicyMode::kSample);
  sampling.temperature = q.decoding.temperature.value_or(recorded.temperature);
  const std::string order = q.decoding.order.value_or(recorded.order);
  sampling.ranked = order != "simultaneous";
  sampling.reserve = order == "reserved";
  // Under PIBT the order is PIBT's own, whatever the policy decodes.
  if (guard == Guard::kPibt) sampling.ranked = sampling.reserve = false;
  sampling.shield = guard == Guard::kShield;
  sampling.pibt = guard == Guard::kPibt;
  if (sampling.pibt) {
    spdlog::info("{}: PIBT with ties among equally short moves broken by the policy", q.method);
    return std::make_unique<LearnedController>(q.method, std::move(policy), sampling);
  }
  spdlog::info("{}: {}{} decoding{} ({})", q.method,
               sampling.reserve  ? "ranked, reserved, "
               : sampling.ranked ? "ranked "
                                 : "",
               sampling.mode == PolicyMode::kArgmax ? "argmax" : "sample",
               sampling.mode == PolicyMode::kArgmax
                   ? ""
                   : fmt::format(" at temperature {}", sampling.temperature),
               q.decoding.mode   ? "--policy-mode"
               : policy.decoding ? "recorded in the policy file"
                                 : "the default");
  return std::make_unique<LearnedController>(q.method, std::move(policy), sampling);
}

std::unique_ptr<Controller> plain(const MethodRequest& q) { return make_learned(q, Guard::kNone); }
std::unique_ptr<Controller> shielded(const MethodRequest& q) {
  return make_learned(q, Guard::kShield);
}
std::unique_ptr<Controller> pibt_guided(const MethodRequest& q) {
  return make_learned(q, Guard::kPibt);
}

// LaCAM whose generator breaks ties by the policy (policy/policy_preferences.h).
std::unique_ptr<Controller> lacam_guided(const MethodRequest& q) {
  LoadedPolicy policy = load_policy(q.policy_path);
  const std::string kind = q.method.substr(0, q.method.find('+'));
  if (policy.kind != kind) {
    throw InputError(policy.path, 0,
                     "holds a " + policy.kind + " policy, not one for --method " + q.method);
  }
  spdlog::info("{}: LaCAM with ties broken by the policy", q.method);
  return std::make_unique<PlannerController>(make_policy_lacam(q.method, std::move(policy)),
                                             q.options.limits);
}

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
  r.add({"graphprox+pibt", "PIBT, ties among equally short moves broken by a GraphProx policy",
         true, false, "graphprox", pibt_guided});
  r.add({"graphprox+lacam", "LaCAM, ties among equally short moves broken by a GraphProx policy",
         true, true, "graphprox", lacam_guided});
  r.add({"mappo+lacam", "LaCAM, ties among equally short moves broken by a MAPPO CNN policy", true,
         true, "mappo", lacam_guided});
  r.add({"mappo+pibt", "PIBT, ties among equally short moves broken by a MAPPO CNN policy", true,
         false, "mappo", pibt_guided});
}

}  // namespace gp
