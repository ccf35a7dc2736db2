#pragma once
// The exported policy: one file that stock PyTorch reads with torch.load,
// also with weights_only=True (a torch::pickle_save archive without type
// tags, model/torch_archive.h; files written before that need
// weights_only=False), and that GraphProx reads back exactly. It is a dict:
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
//   "decoding"        optional: how to turn the logits into actions, as
//                     {"mode": "sample" or "argmax", "temperature": T (a
//                     0-dim float64 tensor), "order": "ranked" or
//                     "reserved" (only when not simultaneous; absent means
//                     simultaneous)}; files written before it existed lack it
//
// deploy/python/load_policy.py rebuilds the network in PyTorch from "model"
// and "state_dict" and checks it against the probe.
//
// Loading trusts nothing in the file: every tensor's dtype, shape and storage
// size are checked before use (a truncated zip record gives a tensor whose
// storage is shorter than its shape), and the network rebuilt from
// "weights_proto" must reproduce the probe's outputs, so weights that were
// altered but are still finite are refused too.

#include <optional>
#include <string>

#include "model/actor_critic.h"
#include "model/policy_weights.h"
#include "wire.pb.h"

namespace gp {

struct PolicyProbe {
  ModelInputs inputs;  // owned tensors (not views of a FeatureBatch)
  ModelOutput outputs;
};

// Runs `net` (no grad) on a deep copy of `inputs`.
PolicyProbe make_probe(ActorCriticImpl& net, const ModelInputs& inputs);

// The decoding a policy file recommends (what eval, plan and render use
// unless told otherwise).
struct PolicyDecoding {
  std::string mode = "sample";  // "sample" or "argmax"
  double temperature = 1.0;     // sample: softmax(logits / T), T in [0.01, 100]
  // "simultaneous", "ranked" (PolicySampling::ranked) or "reserved" (ranked,
  // and PolicySampling::reserve)
  std::string order = "simultaneous";
  bool operator==(const PolicyDecoding& o) const {
    return mode == o.mode && temperature == o.temperature && order == o.order;
  }
};

// The decoding a network trains with: sample at temperature 1, ranked when
// it was trained with ranked intents, reserved with reserved intents.
PolicyDecoding trained_decoding(const ModelSpec& spec);

// Throws std::invalid_argument naming the field for an unknown mode or a
// temperature out of range.
void validate(const PolicyDecoding& decoding);

// Whether a network can decode ranked: only one that exchanges intents (the
// order changes what its last round reads; others have nothing to rank).
bool can_decode_ranked(const ModelSpec& spec);

// validate(decoding), and ranked or reserved only where can_decode_ranked(spec).
void validate(const PolicyDecoding& decoding, const ModelSpec& spec);

// Largest |recomputed - recorded| the probe check allows, on top of a relative
// 1e-4: the same build reproduces the probe exactly; other BLAS builds or
// thread counts differ in the last bits.
inline constexpr double kProbeTolerance = 1e-4;

// The weights' tensors as a state dict {name: float32 tensor} (copies).
c10::Dict<std::string, torch::Tensor> state_dict_of(const graphprox::proto::PolicyWeights& weights);

// Writes atomically (util/atomic_file.h). Throws std::runtime_error naming
// the path when it cannot be written. Without `decoding` the file records
// none (as files written before the field existed).
void save_policy_file(const std::string& path, const graphprox::proto::PolicyWeights& weights,
                      const PolicyProbe& probe,
                      const std::optional<PolicyDecoding>& decoding = PolicyDecoding{});

struct PolicyFile {
  graphprox::proto::PolicyWeights weights;
  PolicyProbe probe;
  std::optional<PolicyDecoding> decoding;  // none in older files
  LoadedModel model;                       // the network, checked against the probe
  double probe_difference = 0.0;           // the largest difference the check found
};

// Throws InputError naming the path for a file that is missing, unreadable,
// not a GraphProx policy file of a known format version, damaged (a tensor
// of the wrong type, shape or size), whose weights do not fit the network
// they name, or whose network does not reproduce its probe.
PolicyFile load_policy_file(const std::string& path);
// The same on the file's bytes; errors name `path`.
PolicyFile parse_policy_file(const std::string& bytes, const std::string& path);

}  // namespace gp
