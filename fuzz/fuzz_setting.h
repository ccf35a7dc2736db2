#pragma once
// The fixed settings the fuzz targets decode against, shared with
// write_seeds.cc so the committed seeds are valid inputs: the learner's map,
// robots and chunk length for fuzz_chunk, the run id and receiver kinds for
// fuzz_envelope, the networks an actor expects for fuzz_weights.

#include <google/protobuf/stubs/logging.h>

#include <memory>
#include <vector>

#include "modelspec/model_spec.h"
#include "warehouse/grid_map.h"
#include "warehouse/warehouse_generator.h"

namespace gp::fuzz {

// Protobuf logs every string field with invalid UTF-8 it parses: fuzz input
// has plenty, and the logging would fill the logs and slow the run.
inline void silence_protobuf_logs() {
  static const bool once = (google::protobuf::SetLogHandler(nullptr), true);
  (void)once;
}

inline constexpr int kChunkRobots = 3;
inline constexpr int kChunkSteps = 8;
inline constexpr char kRunId[] = "fuzz-run";

// A 12x10 generated warehouse: small, so featurising every scene stays fast.
inline std::shared_ptr<const GridMap> chunk_map() {
  WarehouseSpec spec;
  spec.width = 12;
  spec.height = 10;
  spec.shelf_length = 3;
  spec.seed = 7;
  return std::make_shared<const GridMap>(generate_warehouse(spec));
}

// Tiny networks (a few hundred parameters), one of each kind: the settings
// of two actors' runs that received weights are checked against.
inline std::vector<ModelSpec> actor_specs() {
  ModelSpec graphprox;
  graphprox.kind = ModelKind::kGraphProx;
  graphprox.graphprox.layers = 1;
  graphprox.graphprox.width = 4;
  graphprox.graphprox.actor_radius = 1;
  graphprox.graphprox.hidden = 4;
  ModelSpec mappo;
  mappo.kind = ModelKind::kMappoCnn;
  mappo.mappo_cnn.window_radius = 1;
  mappo.mappo_cnn.channels = 2;
  mappo.mappo_cnn.conv_layers = 1;
  mappo.mappo_cnn.critic_conv_layers = 1;
  mappo.mappo_cnn.hidden = 4;
  return {graphprox, mappo};
}

}  // namespace gp::fuzz
