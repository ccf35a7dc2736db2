#pragma once
// A network to and from the PolicyWeights message: the form the learner
// broadcasts and export writes. The message names the network (GraphProx or
// MAPPO CNN) with all its settings and the features it reads. The round trip
// is bit-exact. Decoding checks everything a message off the wire could get
// wrong (network kind, settings, features, names, shapes, byte counts,
// non-finite values) and throws WeightsError naming the problem, leaving the
// network untouched.

#include <cstdint>
#include <stdexcept>

#include "model/actor_critic.h"
#include "modelspec/model_spec.h"
#include "wire.pb.h"

namespace gp {

class WeightsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every parameter and buffer of `net`, with `spec` and `version`. Throws
// WeightsError when `net` is not the network `spec` describes.
graphprox::proto::PolicyWeights to_weights(ActorCriticImpl& net, const ModelSpec& spec,
                                           uint64_t version);

// The spec the message describes. Throws WeightsError when it names no
// network, or a setting is missing or out of range.
ModelSpec weights_spec(const graphprox::proto::PolicyWeights& weights);

// The weights of a network trained with other features (FeatureSpec) into
// `net`, to start a new run from a policy: the network and its settings must
// be `spec`'s, the features may differ as long as the shapes agree (node
// channels are part of the network's settings). The number of intent
// rounds may differ too, except that a network without rounds does not take
// a message with them: a message without them starts the intent layers at
// their initial values, which leave the logits as they were.
void load_network_weights(const graphprox::proto::PolicyWeights& weights, const ModelSpec& spec,
                          ActorCriticImpl& net);

// Copies the weights into `net`. The message's spec must equal `spec` and
// `net` must be the network `spec` describes.
void load_weights(const graphprox::proto::PolicyWeights& weights, const ModelSpec& spec,
                  ActorCriticImpl& net);

// Scalars in the parameters and buffers of the network `spec` names, worked
// out from the settings without building it (policy_weights_test checks it
// against built networks).
int64_t state_size(const ModelSpec& spec);

struct LoadedModel {
  ModelSpec spec;
  ActorCritic net;
};

// A new network of the kind and settings the message names, holding its
// weights. Draws the discarded initial parameters from LibTorch's global
// generator. Builds only a network whose size (state_size) the message's
// tensors hold, so a small damaged file cannot make it allocate gigabytes;
// for files the user chose, not for messages off the wire.
LoadedModel model_from_weights(const graphprox::proto::PolicyWeights& weights);

// What an actor runs on received weights: as above, but the message must
// name `expected` (network, settings and features), checked before anything
// is built, so a message cannot make an actor allocate a network of its
// choosing (found by fuzz/fuzz_weights: 44 bytes asked for a 64-layer GRU
// net 4096 wide).
LoadedModel model_from_weights(const graphprox::proto::PolicyWeights& weights,
                               const ModelSpec& expected);

}  // namespace gp
