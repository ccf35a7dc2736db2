#pragma once
// A policy from either file a user may hand to eval, plan, render or export:
// an exported policy file (model/policy_file.h, a zip archive) or a learner
// checkpoint (model/checkpoint_file.h), told apart by their first bytes.

#include <optional>
#include <string>

#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "wire.pb.h"

namespace gp {

struct PolicySource {
  graphprox::proto::PolicyWeights weights;
  LoadedModel model;                       // in eval mode
  std::optional<PolicyDecoding> decoding;  // what a policy file records; none for a checkpoint
  bool checkpoint = false;                 // read from a checkpoint (no probe to check)
};

// Throws InputError naming the path for a file that is neither, or is damaged
// (policy files: load_policy_file; checkpoints: load_checkpoint_weights, and
// the weights must fit the network they name).
PolicySource load_policy_source(const std::string& path);

}  // namespace gp
