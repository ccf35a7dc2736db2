#include "model/model_registry.h"

#include <stdexcept>

#include "model/graphprox_net.h"
#include "model/mappo_cnn.h"

namespace gp {
namespace {

// A spec of `kind` whose node channels follow its features.
ModelSpec spec_of(ModelKind kind, bool direction_channels = false, bool priority = false,
                  bool scale_free = false) {
  ModelSpec s;
  s.kind = kind;
  s.features.direction_channels = direction_channels;
  s.features.priority = priority;
  s.features.scale_free = scale_free;
  s.derive_widths();
  return s;
}

std::vector<ModelSpec> graphprox_variants() {
  std::vector<ModelSpec> out;
  for (MessageUpdate update : {MessageUpdate::kLinear, MessageUpdate::kGru})
    for (CriticKind critic : {CriticKind::kPerRobot, CriticKind::kTeam}) {
      ModelSpec s = spec_of(ModelKind::kGraphProx);
      s.graphprox.update = update;
      s.graphprox.critic = critic;
      out.push_back(s);
    }
  out.push_back(spec_of(ModelKind::kGraphProx, /*direction_channels=*/true));
  out.push_back(spec_of(ModelKind::kGraphProx, /*direction_channels=*/true, /*priority=*/true,
                        /*scale_free=*/true));
  return out;
}

std::vector<ModelSpec> mappo_cnn_variants() {
  ModelSpec small = spec_of(ModelKind::kMappoCnn);
  small.mappo_cnn.window_radius = 2;
  small.mappo_cnn.conv_layers = 1;
  small.mappo_cnn.critic_conv_layers = 1;
  small.mappo_cnn.channels = 8;
  small.mappo_cnn.hidden = 16;
  // No scale_free variant: mappo_cnn refuses those features (model_spec.h).
  return {spec_of(ModelKind::kMappoCnn), small,
          spec_of(ModelKind::kMappoCnn, /*direction_channels=*/true),
          spec_of(ModelKind::kMappoCnn, /*direction_channels=*/false, /*priority=*/true)};
}

}  // namespace

const std::vector<ModelInfo>& model_registry() {
  static const std::vector<ModelInfo> models = {
      {ModelKind::kGraphProx, "graphprox", "graphprox", "the GraphProx message-passing GNN",
       [](const ModelSpec& s) -> ActorCritic { return GraphProxNet(s.graphprox).ptr(); },
       graphprox_variants},
      {ModelKind::kMappoCnn, "mappo_cnn", "mappo", "the vanilla MAPPO CNN baseline",
       [](const ModelSpec& s) -> ActorCritic { return MappoCnn(s.mappo_cnn).ptr(); },
       mappo_cnn_variants},
  };
  return models;
}

const ModelInfo& model_info(ModelKind kind) {
  for (const ModelInfo& m : model_registry())
    if (m.kind == kind) return m;
  throw std::invalid_argument("no model registered for kind " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace gp
