#pragma once
// The learner's first look at a trajectory chunk off the wire: every field is
// checked before anything indexes with it, so a bad or foreign chunk is
// dropped with a reason and never reaches the featuriser or the model.

#include <cstdint>
#include <optional>
#include <string>

#include "transport/drop_reason.h"
#include "warehouse/grid_map.h"
#include "wire.pb.h"

namespace gp {

// `reason` is what the caller counts (Status.dropped): one of kMapHash ..
// kEpisodeEnd. `detail` says what exactly was wrong, for the log.
struct ChunkRejection {
  DropReason reason;
  std::string detail;
};

class ChunkValidator {
 public:
  // Chunks must come from `map` (by fingerprint) and the model whose
  // model_fingerprint is `model_hash`, carry `num_robots` robots and
  // 1..max_steps steps.
  ChunkValidator(const GridMap& map, uint64_t model_hash, int num_robots, int max_steps);

  // Nothing when the chunk is well formed.
  std::optional<ChunkRejection> check(const graphprox::proto::TrajectoryChunk& chunk) const;

 private:
  uint64_t map_hash_;
  uint64_t model_hash_;
  int num_nodes_;
  int num_robots_;
  int max_steps_;
};

}  // namespace gp
