#pragma once
// Writes a network as an exported policy file (model/policy_file.h), with a
// probe of the first scenes of the run's tasks: what `graphprox export` and
// the learner's final export both do.

#include <optional>
#include <string>

#include "config/run_config.h"
#include "model/actor_critic.h"
#include "model/policy_file.h"
#include "modelspec/model_spec.h"

namespace gp {

// The file records `decoding` (by default the one the network trains with,
// trained_decoding). Throws std::runtime_error naming `path` when it cannot
// be written.
void export_policy(const RunSetup& setup, const ModelSpec& spec, ActorCriticImpl& net,
                   uint64_t version, const std::string& path, int probe_envs = 2,
                   const std::optional<PolicyDecoding>& decoding = std::nullopt);

}  // namespace gp
