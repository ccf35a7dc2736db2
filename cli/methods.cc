#include "cli/methods.h"

#include "eval/classical_methods.h"
#include "util/input_error.h"

#ifdef GRAPHPROX_WITH_TORCH
#include "policy/learned_controller.h"
#include "policy/learned_methods.h"
#endif

namespace gp::cli {

#ifdef GRAPHPROX_WITH_TORCH

std::string policy_kind(const std::string& path) { return load_policy(path).kind; }

#else

namespace {
[[noreturn]] void no_torch(const std::string& what) {
  throw InputError("--method", 0, what + ": this build has no LibTorch (GRAPHPROX_WITH_TORCH=OFF)");
}

// The names of policy/learned_methods.h, each refusing to run.
void register_learned_methods(MethodRegistry& r) {
  for (const std::string name : {"graphprox", "mappo", "graphprox+shield", "mappo+shield"}) {
    r.add({name, "needs a build with LibTorch", false, false, name.substr(0, name.find('+')),
           [](const MethodRequest& q) -> std::unique_ptr<Controller> { no_torch(q.method); }});
  }
}
}  // namespace

std::string policy_kind(const std::string& path) { no_torch(path); }

#endif

const MethodRegistry& cli_methods() {
  static const MethodRegistry registry = [] {
    MethodRegistry r;
    register_classical_methods(r);
    register_learned_methods(r);
    return r;
  }();
  return registry;
}

}  // namespace gp::cli
