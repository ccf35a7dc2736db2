#pragma once
// Which network a run trains and the settings it is built with, as plain data
// without LibTorch: the config loader resolves one from a config's `model`
// section, PolicyWeights carries one, and model/make_model.h builds the
// network from it.

#include "features/featuriser.h"
#include "modelspec/graphprox_config.h"
#include "modelspec/mappo_cnn_config.h"

namespace gp {

enum class ModelKind {
  kGraphProx,  // the GraphProx GNN (model/graphprox_net.h)
  kMappoCnn,   // the vanilla MAPPO CNN baseline (model/mappo_cnn.h)
};

struct ModelSpec {
  ModelKind kind = ModelKind::kGraphProx;
  GraphProxConfig graphprox;  // used when kind == kGraphProx
  MappoCnnConfig mappo_cnn;   // used when kind == kMappoCnn
  // The featuriser settings the model reads; its node channels must match
  // the chosen config's node_channels.
  FeatureSpec features;

  int node_channels() const {
    return kind == ModelKind::kGraphProx ? graphprox.node_channels : mappo_cnn.node_channels;
  }
};

// The number of node channels the featuriser writes with `features`.
int node_channels_for(const FeatureSpec& features);

// Throws std::invalid_argument for an invalid config of the chosen kind, a
// negative max_distance, or node channels that disagree with the features.
void validate(const ModelSpec& spec);

// Same kind, same config of that kind (the other one is ignored) and same
// features.
bool operator==(const ModelSpec& a, const ModelSpec& b);
inline bool operator!=(const ModelSpec& a, const ModelSpec& b) { return !(a == b); }

// "graphprox" / "mappo_cnn".
const char* to_string(ModelKind kind);

}  // namespace gp
