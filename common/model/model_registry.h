#pragma once
// The actor-critic networks a ModelSpec can name, by kind: each says what it
// is, which learned method runs its policies, how to build it, and a few specs
// that span its structural options. tests/actor_critic_conformance_test.cc
// runs every registered model through the same checks. A new model adds its
// ModelKind and config (modelspec/), its network file here and one line in
// model_registry.cc.

#include <functional>
#include <string>
#include <vector>

#include "model/actor_critic.h"
#include "modelspec/model_spec.h"

namespace gp {

struct ModelInfo {
  ModelKind kind;
  std::string name;         // to_string(kind): "graphprox", "mappo_cnn"
  std::string method;       // the learned method that runs its policies
  std::string description;  // one line
  // Builds the network of a spec of this kind (validated by make_model).
  std::function<ActorCritic(const ModelSpec&)> build;
  // Valid specs of this kind, the default first, that together exercise
  // every structural option; one of them reads the direction channels.
  std::function<std::vector<ModelSpec>()> variants;
};

// Every model, in ModelKind order.
const std::vector<ModelInfo>& model_registry();
// Throws std::invalid_argument for a kind nobody registered.
const ModelInfo& model_info(ModelKind kind);

}  // namespace gp
