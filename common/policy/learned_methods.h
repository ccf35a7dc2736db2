#pragma once
// The learned methods: "graphprox" and "mappo" run an exported policy
// (policy/learned_controller.h), each also as "<name>+shield" with
// eval/conflict_shield.h between the policy and the simulator.

#include "eval/method_registry.h"

namespace gp {

void register_learned_methods(MethodRegistry& registry);

}  // namespace gp
