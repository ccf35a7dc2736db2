#pragma once
// The vanilla MAPPO CNN baseline's hyper-parameters, as plain data without
// LibTorch (the config file and the PolicyWeights message carry the same
// fields). Defaults next to the component. See model/mappo_cnn.h for the
// network these build.

#include "features/feature_batch.h"

namespace gp {

struct MappoCnnConfig {
  // C of the FeatureBatch: kNumBaseNodeChannels, + kNumDirectionChannels with
  // FeatureSpec::direction_channels, + 1 with FeatureSpec::priority.
  int node_channels = kNumBaseNodeChannels;
  // R of the FeatureBatch: kNumRobotFeatures, + 1 with FeatureSpec::priority.
  // Derived from the features where the spec is built (no proto field).
  int robot_features = kNumRobotFeatures;
  // r: each robot's actor sees the (2r+1)^2 window around its cell (>= 1). The
  // default 5 gives an 11x11 view, the receptive field of GraphProx's default
  // actor (radius 2 after 3 message-passing layers).
  int window_radius = 5;
  int channels = 32;           // channels of every convolution (>= 1)
  int conv_layers = 2;         // actor: unpadded 3x3 convolutions (1 .. window_radius)
  int critic_conv_layers = 3;  // critic: 3x3 stride-2 convolutions over the grid (>= 1)
  int hidden = 64;             // width of the actor and critic MLPs' hidden layers (>= 1)
};

// Throws std::invalid_argument naming the offending field.
void validate(const MappoCnnConfig& config);

bool operator==(const MappoCnnConfig& a, const MappoCnnConfig& b);
inline bool operator!=(const MappoCnnConfig& a, const MappoCnnConfig& b) { return !(a == b); }

}  // namespace gp
