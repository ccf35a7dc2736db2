#include "cli/learned_methods.h"

#include "util/input_error.h"

#ifdef GRAPHPROX_WITH_TORCH
#include "policy/learned_controller.h"
#endif

namespace gp::cli {

bool is_learned_method(const std::string& method) {
  return method == "graphprox" || method == "mappo";
}

std::string learned_method_names() { return "graphprox, mappo"; }

#ifdef GRAPHPROX_WITH_TORCH

std::string policy_kind(const std::string& path) { return load_policy(path).kind; }

std::unique_ptr<Controller> make_learned_controller(const std::string& method,
                                                    const std::string& policy_path,
                                                    PolicySampling sampling) {
  return std::make_unique<LearnedController>(method, policy_path, sampling);
}

#else

namespace {
[[noreturn]] void no_torch(const std::string& what) {
  throw InputError("--method", 0, what + ": this build has no LibTorch (GRAPHPROX_WITH_TORCH=OFF)");
}
}  // namespace

std::string policy_kind(const std::string& path) { no_torch(path); }

std::unique_ptr<Controller> make_learned_controller(const std::string& method, const std::string&,
                                                    PolicySampling) {
  no_torch(method);
}

#endif

}  // namespace gp::cli
