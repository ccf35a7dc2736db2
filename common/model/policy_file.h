#pragma once
// The exported policy: one file that stock PyTorch reads with torch.load (a
// torch::pickle_save archive) and that GraphProx reads back exactly. It is a
// dict:
//
//   "format"          "graphprox-policy"
//   "format_version"  1
//   "version"         the policy version (learner updates) it was taken at
//   "model"           the PolicyWeights message without its tensors, as nested
//                     dicts of plain values (which network, its settings)
//   "state_dict"      {parameter or buffer name: float32 tensor}
//   "probe"           one sample input and this build's outputs for it:
//                     {"inputs": {node, free_mask, cell_of_node, edge_index,
//                      robot, robot_cell, robot_node, action_mask},
//                      "logits": [B, N, 5], "values": [B, N]}
//   "weights_proto"   uint8 tensor: the serialised PolicyWeights message,
//                     from which C++ reloads the network bit-exactly
//
// deploy/python/load_policy.py rebuilds the network in PyTorch from "model"
// and "state_dict" and checks it against the probe.

#include <string>

#include "graphprox.pb.h"
#include "model/actor_critic.h"

namespace gp {

struct PolicyProbe {
  ModelInputs inputs;  // owned tensors (not views of a FeatureBatch)
  ModelOutput outputs;
};

// Runs `net` (no grad) on a deep copy of `inputs`.
PolicyProbe make_probe(ActorCriticImpl& net, const ModelInputs& inputs);

// Writes atomically (util/atomic_file.h). Throws std::runtime_error naming
// the path when it cannot be written.
void save_policy_file(const std::string& path, const graphprox::proto::PolicyWeights& weights,
                      const PolicyProbe& probe);

struct PolicyFile {
  graphprox::proto::PolicyWeights weights;
  PolicyProbe probe;
};

// Throws InputError naming the path for a file that is missing, unreadable or
// not a GraphProx policy file of a known format version.
PolicyFile load_policy_file(const std::string& path);

}  // namespace gp
