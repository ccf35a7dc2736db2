#pragma once
// The learned methods: "graphprox" and "mappo" run an exported policy
// (policy/learned_controller.h), each also as "<name>+shield" with
// eval/conflict_shield.h between the policy and the simulator, and as
// "<name>+pibt", PIBT with ties among equally short moves broken by the policy.

#include "eval/method_registry.h"

namespace gp {

void register_learned_methods(MethodRegistry& registry);

}  // namespace gp
