#pragma once
// An exported policy (model/policy_file.h) as a Controller: every step it
// featurises the scene, runs the network (no grad, one scene) and picks each
// robot's action from the masked policy. Illegal actions have probability 0,
// so they are never chosen. With PolicySampling::pibt the probabilities are
// instead each robot's preference order in one PIBT step (planners/pibt.h):
// the policy proposes, PIBT keeps the moves free of conflicts.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/conflict_shield.h"
#include "eval/controller.h"
#include "eval/pibt_controller.h"
#include "features/featuriser.h"
#include "model/actor_critic.h"
#include "model/policy_file.h"
#include "modelspec/model_spec.h"
#include "util/rng.h"

namespace gp {

struct LoadedPolicy {
  std::string kind;  // "graphprox" or "mappo"
  uint64_t version = 0;
  ModelSpec spec;  // what the network is and reads
  ActorCritic model;
  std::optional<PolicyDecoding> decoding;  // recorded in the file; none in old files, checkpoints
  std::string path;
};

// Reads a policy file or a learner checkpoint (model/policy_source.h);
// InputError naming the path when it is neither, is damaged, or its weights
// do not fit the network they name.
LoadedPolicy load_policy(const std::string& path);

class LearnedController final : public Controller {
 public:
  // `method` is the name the user asked for ("graphprox" or "mappo"); an
  // InputError names `policy_path` when the file holds the other kind.
  LearnedController(const std::string& method, const std::string& policy_path,
                    PolicySampling sampling);
  // The same with a policy already loaded.
  LearnedController(const std::string& method, LoadedPolicy policy, PolicySampling sampling);

  std::string name() const override { return name_; }
  void begin_episode(const WarehouseSim& sim, uint64_t seed) override;
  void act(const WarehouseSim& sim, uint8_t* actions) override;

 private:
  // The logits divided by the sampling temperature.
  torch::Tensor scaled(const torch::Tensor& logits) const;
  // One robot's move from its probabilities and legal actions, but for
  // `banned` (-1: none), drawn from the others in proportion.
  int choose_action(const float* p, const uint8_t* legal, int banned = -1);

  std::string name_;
  PolicySampling sampling_;
  ConflictShield shield_;
  LoadedPolicy policy_;
  std::unique_ptr<Featuriser> featuriser_;  // per map, built on first use
  const GridMap* featurised_map_ = nullptr;
  FeatureBatch batch_;
  Rng rng_;
  // sampling_.pibt, or the priorities of FeatureSpec::pibt_priority
  PibtController pibt_{PibtController::Ties::kSimulator};
  std::vector<uint8_t> pibt_moves_;  // pibt_priority without sampling_.pibt: not taken
};

}  // namespace gp
