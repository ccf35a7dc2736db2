#pragma once
// The learned methods of the command line. With LibTorch they run an exported
// policy (policy/learned_controller.h); a build without it knows their names
// and says it cannot run them.

#include <memory>
#include <optional>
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

// The decoding the command line asks for. What it leaves unset comes from the
// policy file's recorded decoding, else sample at temperature 1 (the decoding
// PPO trains with; argmax deadlocks head-on, RESULTS.md).
struct DecodingFlags {
  std::optional<PolicyMode> mode;
  std::optional<double> temperature;
  bool shield = false;
};

std::unique_ptr<Controller> make_learned_controller(const std::string& method,
                                                    const std::string& policy_path,
                                                    const DecodingFlags& flags);

}  // namespace gp::cli
