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
  int robot_features() const {
    return kind == ModelKind::kGraphProx ? graphprox.robot_features : mappo_cnn.robot_features;
  }
  // Sets both configs' node_channels and robot_features from `features`.
  void derive_widths() {
    graphprox.node_channels = mappo_cnn.node_channels = num_node_channels(features);
    graphprox.robot_features = mappo_cnn.robot_features = num_robot_features(features);
  }
};

// The number of node channels the featuriser writes with `features`
// (num_node_channels), and of robot features (num_robot_features).
int node_channels_for(const FeatureSpec& features);
int robot_features_for(const FeatureSpec& features);

// Throws std::invalid_argument for an invalid config of the chosen kind, a
// negative max_distance, node channels or robot features that disagree with
// the features, or mappo_cnn with scale_free features (its own-goal plane
// reads the goal offset in cells, which scale_free features do not carry).
void validate(const ModelSpec& spec);

// Same kind, same config of that kind (the other one is ignored) and same
// features.
bool operator==(const ModelSpec& a, const ModelSpec& b);
inline bool operator!=(const ModelSpec& a, const ModelSpec& b) { return !(a == b); }

// "graphprox" / "mappo_cnn".
const char* to_string(ModelKind kind);

}  // namespace gp
