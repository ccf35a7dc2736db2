#pragma once
// ModelSpec to and from its protobuf form (proto ModelConfig, also carried by
// PolicyWeights). Reading checks every field: a run config may leave fields
// out (the component's defaults apply), a weights message must give them all.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "config.pb.h"
#include "modelspec/model_spec.h"
#include "wire.pb.h"

namespace gp {

// A bad field of a model message. field() is its dotted path inside
// ModelConfig ("graphprox.width"), reason() what is wrong with it
// ("must be >= 1, got 0"); what() is "field: reason".
class ModelSpecError : public std::invalid_argument {
 public:
  ModelSpecError(const std::string& field, const std::string& reason)
      : std::invalid_argument(field + ": " + reason), field_(field), reason_(reason) {}
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string field_, reason_;
};

enum class MissingFields {
  kUseDefaults,  // a run config: missing fields (and a missing kind) take the defaults
  kReject,       // a weights message: every field must be present
};

// Every field set.
::graphprox::proto::GraphProxModel to_proto(const GraphProxConfig& config);
::graphprox::proto::MappoCnnModel to_proto(const MappoCnnConfig& config);
::graphprox::proto::FeatureConfig to_proto(const FeatureSpec& features);
::graphprox::proto::ModelConfig to_proto(const ModelSpec& spec);

// The spec the message describes; node_channels follows the features (a
// value that is given must equal it). The result passes validate(). Throws
// ModelSpecError for the first bad or (with kReject) missing field.
ModelSpec model_spec_from_proto(const ::graphprox::proto::ModelConfig& message,
                                MissingFields missing);

// FNV-1a of the deterministic serialisation of to_proto(spec): equal specs
// give equal fingerprints (TrajectoryChunk.model_hash). Never 0.
uint64_t model_fingerprint(const ModelSpec& spec);

}  // namespace gp
