#pragma once
// The methods without a policy: random, greedy, pibt, cbs.

#include "eval/method_registry.h"

namespace gp {

void register_classical_methods(MethodRegistry& registry);

}  // namespace gp
