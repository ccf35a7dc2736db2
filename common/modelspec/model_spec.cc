#include "modelspec/model_spec.h"

#include <stdexcept>
#include <string>

namespace gp {

int node_channels_for(const FeatureSpec& features) { return num_node_channels(features); }

int robot_features_for(const FeatureSpec& features) { return num_robot_features(features); }

void validate(const ModelSpec& spec) {
  if (spec.kind == ModelKind::kGraphProx) {
    validate(spec.graphprox);
  } else {
    validate(spec.mappo_cnn);
  }
  if (spec.features.max_distance < 0) {
    throw std::invalid_argument("FeatureSpec.max_distance must be >= 0, got " +
                                std::to_string(spec.features.max_distance));
  }
  const int expected = node_channels_for(spec.features);
  if (spec.node_channels() != expected) {
    throw std::invalid_argument(std::string(to_string(spec.kind)) + " node_channels must be " +
                                std::to_string(expected) + " (the featuriser's), got " +
                                std::to_string(spec.node_channels()));
  }
  const int robot = robot_features_for(spec.features);
  if (spec.robot_features() != robot) {
    throw std::invalid_argument(std::string(to_string(spec.kind)) + " robot_features must be " +
                                std::to_string(robot) + " (the featuriser's), got " +
                                std::to_string(spec.robot_features()));
  }
  if (const auto conflict = feature_conflict(spec.features))
    throw std::invalid_argument("features." + conflict->field + " " + conflict->reason);
  if (spec.kind == ModelKind::kMappoCnn && spec.features.scale_free) {
    throw std::invalid_argument(
        "mappo_cnn cannot read scale_free features: its own-goal plane needs the goal offset in "
        "cells");
  }
}

bool operator==(const ModelSpec& a, const ModelSpec& b) {
  if (a.kind != b.kind) return false;
  if (a.features.direction_channels != b.features.direction_channels ||
      a.features.max_distance != b.features.max_distance ||
      a.features.route_around_parked != b.features.route_around_parked ||
      a.features.scale_free != b.features.scale_free ||
      a.features.priority != b.features.priority ||
      a.features.pibt_priority != b.features.pibt_priority ||
      a.features.hold_unsafe_goals != b.features.hold_unsafe_goals ||
      a.features.hold_patience != b.features.hold_patience ||
      a.features.hold_protected_stall != b.features.hold_protected_stall ||
      a.features.hold_release_in_the_way != b.features.hold_release_in_the_way ||
      a.features.hold_joint_arrivals != b.features.hold_joint_arrivals ||
      a.features.hold_release_when_trapped != b.features.hold_release_when_trapped)
    return false;
  return a.kind == ModelKind::kGraphProx ? a.graphprox == b.graphprox : a.mappo_cnn == b.mappo_cnn;
}

const char* to_string(ModelKind kind) {
  return kind == ModelKind::kMappoCnn ? "mappo_cnn" : "graphprox";
}

}  // namespace gp
