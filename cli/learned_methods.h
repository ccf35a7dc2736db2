#pragma once
// The learned methods of the command line. With LibTorch they run an exported
// policy (policy/learned_controller.h); a build without it knows their names
// and says it cannot run them.

#include <memory>
#include <string>

#include "eval/controller.h"

namespace gp::cli {

// "graphprox" and "mappo", each also as "<name>+shield" (the same policy with
// eval/conflict_shield.h between it and the simulator).
bool is_learned_method(const std::string& method);
// The policy kind a learned method runs: "graphprox+shield" -> "graphprox".
std::string learned_kind(const std::string& method);
std::string learned_method_names();

// The method a policy file was trained for ("graphprox" or "mappo");
// InputError naming the file when it is not a policy file.
std::string policy_kind(const std::string& path);

std::unique_ptr<Controller> make_learned_controller(const std::string& method,
                                                    const std::string& policy_path,
                                                    PolicySampling sampling);

}  // namespace gp::cli
