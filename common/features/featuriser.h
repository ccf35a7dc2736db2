#pragma once
// The featuriser: scenes (robot nodes, goal nodes, done flags) on one map in,
// model inputs out. Actors featurise their shard of simulators before
// inference; the learner rebuilds the same tensors from the compact scenes a
// trajectory chunk carries, so both must use the same map and FeatureSpec.
// The output layout is documented in features/feature_batch.h, the per-map
// buffers (free mask, cell_of_node, edge index) in features/map_tensors.h.
//
// Allocation: the first call for a given batch shape sizes the FeatureBatch,
// and the first sight of a goal node computes its BFS distance table (kept
// for the featuriser's lifetime). After that, featurise() allocates nothing;
// for lifelong goals, cache_all_goals() computes every table up front. With
// FeatureSpec::route_around_parked, tables around each new set of parked
// robots are computed and cached as they are met (features/parked_distances.h).
//
// Not thread-safe (the distance tables are filled lazily): give each thread
// its own Featuriser.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "features/feature_batch.h"
#include "features/map_tensors.h"
#include "features/parked_distances.h"
#include "planners/distance_table.h"
#include "sim/vec_sim.h"
#include "sim/warehouse_sim.h"
#include "warehouse/grid_map.h"

namespace gp {

struct FeatureSpec {
  // Adds the kNumDirectionChannels node channels (each robot's shortest-path
  // moves, written on its cell), so message passing sees where neighbours
  // want to go. Off by default: C = kNumBaseNodeChannels.
  bool direction_channels = false;
  // Normaliser of kRobotDistance. 0 (the default) means the map's diameter,
  // computed at construction (see map_diameter); set it to keep the feature's
  // scale fixed across maps or to skip that cost on very large maps. Values
  // can exceed 1 when it is below the diameter.
  int max_distance = 0;
  // Distances (kRobotDistance, kRobotDistanceDelta, direction channels) are
  // measured around robots parked on their goals: a done robot is an obstacle
  // to the others. Where parked robots wall a robot off from its goal, its
  // plain map distances are used. Off by default.
  bool route_around_parked = false;
  // Features that read the same on a floor of any size (feature_batch.h): the
  // goal offset as a unit L1 direction, kRobotDistance as
  // distance_transform(d) (0 when unreachable), kRobotX and kRobotY written
  // as 0. max_distance is then not used and the map's diameter not computed.
  // Off by default.
  bool scale_free = false;
  // Each robot's PIBT priority (SceneView::priority) as two more robot
  // features (kRobotElapsed, kRobotTie: R = kNumRobotFeatures + 2) and two
  // more node channels, the last, at the cell of each robot that is not
  // done. Off by default.
  bool priority = false;
  // With priority: the priorities are those of a PIBT expert run alongside
  // the robots (PibtStepper::priorities after update_priorities, for the
  // step about to be decided) instead of the simulator's: a robot held back
  // from an unsafe goal reads elapsed 0, and a robot that stalls gets a new
  // tie-breaker, as PIBT orders them. Whoever builds the scenes supplies them
  // (SceneView::priority); the actors and LearnedController do. Off by
  // default.
  bool pibt_priority = false;
  // With pibt_priority: a robot that expert's goal rule holds back
  // (SceneView::held, PibtStepper::held) may not step onto its goal; the
  // action mask forbids that move. Its features stay as they are (the move
  // still reads as one step closer), so only the mask depends on the flags.
  // Off by default.
  bool hold_unsafe_goals = false;
  // With hold_unsafe_goals: a robot held back for more than this many steps
  // in a row is let go (HoldLimits::patience), so that a hold the floor
  // cannot resolve (a held robot waiting in a 1-wide corridor the others must
  // pass) does not block it for good. 0, the default: held as long as the
  // expert holds it.
  int hold_patience = 0;
  // With hold_unsafe_goals: a held robot is let go once the robot it protects
  // has not come closer to its goal for more than this many steps
  // (HoldLimits::protected_stall): the hold lasts as long as it lets that
  // robot through, on a floor of any size. With hold_patience as well, the
  // robot is let go once past both. 0, the default: no such limit.
  int hold_protected_stall = 0;
  // With a hold limit: only a held robot standing in the way of the robot it
  // protects is let go past it (HoldLimits::only_in_the_way); elsewhere a
  // hold lasts as long as the expert's. Off by default.
  bool hold_release_in_the_way = false;
  // With a hold limit: only a held robot with no move left but onto its goal
  // (HoldLimits::only_when_trapped) is let go past it. Off by default.
  bool hold_release_when_trapped = false;
  // With hold_unsafe_goals: as robots choose their moves in order (PIBT's
  // with ranked or reserved decoding, else the robots' own), a robot may not step onto its goal
  // when that, together with the arrivals chosen before it this step, would cut another robot off
  // from its goal (PibtStepper::arrival_fits). The held flags test one
  // arrival at a time; this closes the walls two arrivals make together.
  // Only the move chosen changes, not the features or the mask. Off by
  // default.
  bool hold_joint_arrivals = false;
};

// The first option of `spec` that lacks one it needs, as the field's name
// under features and why; nullopt when they fit together.
struct FeatureConflict {
  std::string field, reason;
};
std::optional<FeatureConflict> feature_conflict(const FeatureSpec& spec);

// R of the FeatureBatch with `spec`: kNumRobotFeatures, + 2 with priority.
inline int num_robot_features(const FeatureSpec& spec) {
  return kNumRobotFeatures + (spec.priority ? kNumPriorityFeatures : 0);
}
// C of the FeatureBatch with `spec`: kNumBaseNodeChannels, + the direction
// channels, + the two priority channels.
inline int num_node_channels(const FeatureSpec& spec) {
  return kNumBaseNodeChannels + (spec.direction_channels ? kNumDirectionChannels : 0) +
         (spec.priority ? kNumPriorityFeatures : 0);
}

// One scene, borrowed from the caller for the duration of a call. Node ids
// follow GridMap; done may be null (no robot is done). priority, read only
// with FeatureSpec::priority, holds each robot's PIBT priority
// (WarehouseSim::priority: steps since its last goal + a tie-breaker in
// [0, 1)); null means 0 for every robot. around_parked, read only with
// FeatureSpec::route_around_parked, lends each robot's distances to its goal
// around the robots done now, from a caller that keeps them anyway (PIBT's
// repaired tables, PibtStepper::distance_tables); values on the done robots'
// nodes are not read. Null: the featuriser computes its own. held, read
// only with FeatureSpec::hold_unsafe_goals, flags the robots held back from
// their goals (PibtStepper::held); null means none.
struct SceneView {
  const int32_t* positions = nullptr;
  const int32_t* goals = nullptr;
  const uint8_t* done = nullptr;
  int num_robots = 0;
  const float* priority = nullptr;
  const int32_t* const* around_parked = nullptr;
  const uint8_t* held = nullptr;
};

class Featuriser {
 public:
  // Throws std::invalid_argument for a negative max_distance.
  explicit Featuriser(std::shared_ptr<const GridMap> map, FeatureSpec spec = {});

  const GridMap& map() const { return *map_; }
  const FeatureSpec& spec() const { return spec_; }
  const MapTensors& map_tensors() const { return tensors_; }
  int num_node_channels() const { return channels_; }
  int num_robot_features() const { return robot_features_; }
  // The normaliser of kRobotDistance; 0 with FeatureSpec::scale_free (unused).
  int max_distance() const { return max_distance_; }

  // A batch sized for `num_envs` scenes of `num_robots` robots.
  FeatureBatch make_batch(int num_envs, int num_robots) const;

  // Fills `out` (resizing it when its shape differs) from `num_scenes` scenes
  // that all have the same number of robots. Throws std::invalid_argument for
  // no scenes or unequal robot counts, std::out_of_range for a position or
  // goal that is not a node of the map; `out` is then unspecified.
  void featurise(const SceneView* scenes, int num_scenes, FeatureBatch& out);
  // The shard's environments, in order (B = num_envs()), with their
  // simulators' priorities (WarehouseSim::priority). These two also throw
  // std::invalid_argument when the simulator's map has another size or node
  // count than the featuriser's (maps are compared by shape, not cell by cell).
  // They read the simulators' priorities even with FeatureSpec::pibt_priority
  // unless given others (export's probe needs only some valid input).
  void featurise(const VecSim& sims, FeatureBatch& out);
  // One environment (B = 1); around_parked and held as in SceneView;
  // priority, when set, replaces the simulator's.
  void featurise(const WarehouseSim& sim, FeatureBatch& out,
                 const int32_t* const* around_parked = nullptr, const float* priority = nullptr,
                 const uint8_t* held = nullptr);

  // Computes the distance table of every node: num_nodes BFS runs and
  // num_nodes^2 int32 of memory (4 MB for 1,000 nodes).
  void cache_all_goals();

 private:
  void check_map(const GridMap& other) const;
  const int32_t* distances_to(int goal);
  void featurise_scene(const SceneView& scene, int b, FeatureBatch& out);
  // The distance table robot `i` of `scene` is featurised with; *lent when
  // it is the caller's (SceneView::around_parked), whose parked nodes
  // write_robot must treat as unreachable.
  const int32_t* robot_distances(const SceneView& scene, int i, bool any_parked, bool* lent);
  // `closed`, when set, marks nodes to read as unreachable in `dist`.
  // `held`: the move onto `goal` is masked (FeatureSpec::hold_unsafe_goals).
  void write_robot(int pos, const int32_t* dist, const uint8_t* closed, int goal, bool done,
                   bool held, float priority, float* feat, uint8_t* mask, float* direction);

  std::shared_ptr<const GridMap> map_;
  FeatureSpec spec_;
  MapTensors tensors_;
  int channels_;
  int robot_features_;
  int max_distance_;
  std::vector<float> scene_template_;  // [C, H, W]: static channels, the rest 0
  DistanceCache cache_;
  std::vector<const int32_t*> table_of_goal_;  // by goal node; null until computed
  std::vector<SceneView> scenes_;              // scratch for the simulator overloads
  ParkedDistances parked_;                     // route_around_parked only
  std::vector<int32_t> parked_nodes_;          // scratch: a scene's parked nodes
  std::vector<uint8_t> parked_mask_;           // by node: parked_nodes_ of a scene with lent tables
};

}  // namespace gp
