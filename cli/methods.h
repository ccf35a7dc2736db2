#pragma once
// The methods of the command line: the classical ones and the learned ones.
// A build without LibTorch knows the learned names and says it cannot run
// them.

#include <string>

#include "eval/method_registry.h"

namespace gp::cli {

// Every method, in the order --help lists them; registered on first use.
const MethodRegistry& cli_methods();

// The policy kind a policy file was trained for ("graphprox" or "mappo");
// InputError naming the file when it is not a policy file.
std::string policy_kind(const std::string& path);

}  // namespace gp::cli
