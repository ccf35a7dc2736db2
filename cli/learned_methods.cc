#include "cli/learned_methods.h"

#include "util/input_error.h"

#ifdef GRAPHPROX_WITH_TORCH
#include <spdlog/spdlog.h>

#include "policy/learned_controller.h"
#endif

namespace gp::cli {

std::string learned_kind(const std::string& method) {
  const std::string kind = method.substr(0, method.find('+'));
  if (kind != "graphprox" && kind != "mappo") return "";
  return method.size() == kind.size() || method.substr(kind.size()) == "+shield" ? kind : "";
}

bool is_learned_method(const std::string& method) { return !learned_kind(method).empty(); }

std::string learned_method_names() { return "graphprox, mappo, graphprox+shield, mappo+shield"; }

#ifdef GRAPHPROX_WITH_TORCH

std::string policy_kind(const std::string& path) { return load_policy(path).kind; }

std::unique_ptr<Controller> make_learned_controller(const std::string& method,
                                                    const std::string& policy_path,
                                                    const DecodingFlags& flags) {
  LoadedPolicy policy = load_policy(policy_path);
  const PolicyDecoding recorded = policy.decoding.value_or(PolicyDecoding{});
  PolicySampling sampling;
  sampling.mode =
      flags.mode.value_or(recorded.mode == "argmax" ? PolicyMode::kArgmax : PolicyMode::kSample);
  sampling.temperature = flags.temperature.value_or(recorded.temperature);
  sampling.shield = flags.shield;
  spdlog::info("{}: {} decoding{} ({})", method,
               sampling.mode == PolicyMode::kArgmax ? "argmax" : "sample",
               sampling.mode == PolicyMode::kArgmax
                   ? ""
                   : fmt::format(" at temperature {}", sampling.temperature),
               flags.mode        ? "--policy-mode"
               : policy.decoding ? "recorded in the policy file"
                                 : "the default");
  return std::make_unique<LearnedController>(method, std::move(policy), sampling);
}

#else

namespace {
[[noreturn]] void no_torch(const std::string& what) {
  throw InputError("--method", 0, what + ": this build has no LibTorch (GRAPHPROX_WITH_TORCH=OFF)");
}
}  // namespace

std::string policy_kind(const std::string& path) { no_torch(path); }

std::unique_ptr<Controller> make_learned_controller(const std::string& method, const std::string&,
                                                    const DecodingFlags&) {
  no_torch(method);
}

#endif

}  // namespace gp::cli
