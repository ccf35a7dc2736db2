#pragma once
// The learner's first look at a trajectory chunk off the wire: every field is
// checked before anything indexes with it, so a bad or foreign chunk is
// dropped with a reason and never reaches the featuriser or the model.

#include <cstdint>
#include <optional>
#include <string>

#include "floors/floor_cache.h"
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

class ChunkValidator;
struct RunSetup;
// The validator of a run: its map, model, robots and chunk length; with
// training floors the floors through `floors`, with imitation the expert's labels.
ChunkValidator run_chunk_validator(const RunSetup& setup, FloorCache* floors);

class ChunkValidator {
 public:
  // Chunks must come from `map` (by fingerprint) and the model whose
  // model_fingerprint is `model_hash`, carry `num_robots` robots and
  // 1..max_steps steps.
  ChunkValidator(const GridMap& map, uint64_t model_hash, int num_robots, int max_steps);
  // Training floors: every chunk carries its floor (rebuilt through `cache`,
  // its fingerprint equal to map_hash) and 1..max_robots robots, at most
  // the floor's nodes; the run's map and robot count no longer apply.
  void expect_floors(FloorCache* cache, int max_robots);
  // Imitation: every chunk carries an expert action per robot and step.
  void expect_expert_actions() { expert_actions_ = true; }
  // Imitation of prioritised plans: every chunk also flags, per robot and
  // step, the labels that are a plan's (expert_planned).
  void expect_expert_planned() { expert_planned_ = true; }
  // The model reads PIBT priorities: every state carries them, finite.
  void expect_priorities() { priorities_ = true; }
  // The model holds robots back from unsafe goals: every state carries a
  // held flag per robot.
  void expect_held() { held_ = true; }

  // Nothing when the chunk is well formed.
  std::optional<ChunkRejection> check(const graphprox::proto::TrajectoryChunk& chunk) const;

 private:
  std::optional<ChunkRejection> check_floor(const graphprox::proto::TrajectoryChunk& chunk,
                                            int& num_nodes) const;

  uint64_t map_hash_;
  FloorCache* floors_ = nullptr;
  int max_floor_robots_ = 0;
  bool expert_actions_ = false;
  bool expert_planned_ = false;
  bool priorities_ = false;
  bool held_ = false;
  uint64_t model_hash_;
  int num_nodes_;
  int num_robots_;
  int max_steps_;
};

}  // namespace gp
