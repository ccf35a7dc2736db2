#include "modelspec/mappo_cnn_config.h"

#include <stdexcept>
#include <string>

namespace gp {

void validate(const MappoCnnConfig& c) {
  const auto at_least = [](int value, int lo, const char* field) {
    if (value < lo) {
      throw std::invalid_argument(std::string("MappoCnnConfig.") + field + " must be >= " +
                                  std::to_string(lo) + ", got " + std::to_string(value));
    }
  };
  at_least(c.node_channels, 1, "node_channels");
  at_least(c.robot_features, 1, "robot_features");
  at_least(c.window_radius, 1, "window_radius");
  at_least(c.channels, 1, "channels");
  at_least(c.conv_layers, 1, "conv_layers");
  at_least(c.critic_conv_layers, 1, "critic_conv_layers");
  at_least(c.hidden, 1, "hidden");
  // Each unpadded 3x3 convolution shrinks the window by 2 cells.
  if (c.conv_layers > c.window_radius) {
    throw std::invalid_argument("MappoCnnConfig.conv_layers must be <= window_radius (" +
                                std::to_string(c.window_radius) + "), got " +
                                std::to_string(c.conv_layers));
  }
}

bool operator==(const MappoCnnConfig& a, const MappoCnnConfig& b) {
  return a.node_channels == b.node_channels && a.robot_features == b.robot_features &&
         a.window_radius == b.window_radius && a.channels == b.channels &&
         a.conv_layers == b.conv_layers && a.critic_conv_layers == b.critic_conv_layers &&
         a.hidden == b.hidden;
}

}  // namespace gp
