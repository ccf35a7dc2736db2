#pragma once
// Builds the network a ModelSpec names (model/model_registry.h). Parameters
// are initialised from LibTorch's global generator: call torch::manual_seed
// first for a reproducible network.

#include "model/actor_critic.h"
#include "model/graphprox_net.h"
#include "model/mappo_cnn.h"
#include "model/model_registry.h"
#include "modelspec/model_spec.h"

namespace gp {

// Throws std::invalid_argument for an invalid spec (see validate(ModelSpec)).
inline ActorCritic make_model(const ModelSpec& spec) {
  validate(spec);
  return model_info(spec.kind).build(spec);
}

}  // namespace gp
