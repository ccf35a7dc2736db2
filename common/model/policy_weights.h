#pragma once
// A GraphProxNet to and from the PolicyWeights message: the form the learner
// broadcasts and export writes. The round trip is bit-exact. Decoding checks
// everything a message off the wire could get wrong (model settings, names,
// shapes, byte counts, non-finite values) and throws WeightsError naming the
// problem, leaving the network untouched.

#include <cstdint>
#include <stdexcept>

#include "graphprox.pb.h"
#include "model/graphprox_net.h"

namespace gp {

class WeightsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

graphprox::proto::GraphProxModel to_proto(const GraphProxConfig& config);
// Throws WeightsError for unknown names or out-of-range values.
GraphProxConfig from_proto(const graphprox::proto::GraphProxModel& model);

// Every parameter and buffer of `net`, with its config and `version`.
graphprox::proto::PolicyWeights to_weights(GraphProxNet& net, uint64_t version);

// Copies the weights into `net`, whose config must equal the message's.
void load_weights(const graphprox::proto::PolicyWeights& weights, GraphProxNet& net);

}  // namespace gp
