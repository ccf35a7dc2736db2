#pragma once
// A policy's action probabilities for any joint configuration, as LaCAM's
// move preferences (planners/lacam.h): method "graphprox+lacam" (and
// "mappo+lacam") is LaCAM whose successor generator breaks ties among
// equally short moves by the policy, as graphprox+pibt does online.

#include <memory>
#include <vector>

#include "features/featuriser.h"
#include "planners/lacam.h"
#include "policy/learned_controller.h"

namespace gp {

class PolicyPreferences {
 public:
  explicit PolicyPreferences(LoadedPolicy policy) : policy_(std::move(policy)) {}
  // LacamPreferences: one forward pass (no grad, one scene) on the
  // configuration; writes the masked softmax of the policy, robot by robot.
  void operator()(const std::shared_ptr<const GridMap>& map, const std::vector<int32_t>& nodes,
                  const std::vector<int32_t>& goals, const std::vector<uint8_t>& done,
                  const std::vector<float>& priority, float* out);

 private:
  LoadedPolicy policy_;
  std::unique_ptr<Featuriser> featuriser_;  // per map, built on first use
  const GridMap* featurised_map_ = nullptr;
  FeatureBatch batch_;
};

// LaCAM over `policy` (shared by the calls of one planner), named `method`.
std::unique_ptr<LacamPlanner> make_policy_lacam(const std::string& method, LoadedPolicy policy);

}  // namespace gp
