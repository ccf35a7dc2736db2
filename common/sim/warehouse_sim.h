#pragma once
// One warehouse episode at a time: the rules every policy and planner is
// judged by.
//
// Rules, applied by step() to the joint intended moves of all robots:
//  * An action that leaves the map or enters an obstacle is illegal; it is
//    executed as wait and counted (action_mask() forbids it).
//  * A robot on its goal is done and stays there (unless lifelong goals are on,
//    in which case it gets a new goal from the GoalDispatcher and goes on; a
//    robot the dispatcher has no goal for idles, earning nothing). Under the standard MAPF
//    rule (SimConfig::goal_rule) no robot is ever done: one on its goal may
//    leave again, the episode ends when all are on their goals at once, and a
//    robot's cost is its last arrival.
//  * Vertex conflict: two or more robots intend to end the step on the same
//    node (a waiting robot intends to end on its own node). None of the movers
//    among them moves. Counted as (robots intending that node) - 1.
//  * Edge conflict: two robots intend to swap nodes. Neither moves. Counted
//    once per pair.
//  * Cascade: a robot whose target is held by a robot that stays also stays,
//    repeated until stable. A cascade is a consequence, not an attempt, so it
//    is not counted again. Rotations of three or more robots move.
// After a step no two robots share a node and no two swapped.
//
// Rewards per robot and step (SimConfig::reward): step while off the goal,
// goal on arrival (and -goal for leaving it under the standard rule, so that
// coming back earns nothing), collision when its own move was blocked by a
// conflict, the optional shortest-path progress term, and the optional wall
// charge for arrivals that shut other robots out (stay rule, one-shot).
//
// PIBT's priority per robot (planners/pibt.h): elapsed = steps since the
// robot last reached its goal (0 at reset; a done robot stays at 0; with
// lifelong goals it restarts at 0 on each new goal) plus a per-episode
// tie-breaker in [0, 1) (see priority()).
//
// The object allocates only in its constructor and reset(); step() does not.

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/episode_metrics.h"
#include "sim/goal_dispatcher.h"
#include "sim/sim_config.h"
#include "util/rng.h"
#include "warehouse/grid_map.h"
#include "warehouse/tasks.h"

namespace gp {

class WarehouseSim {
 public:
  // `seed` drives the lifelong goal draws; classic episodes are deterministic
  // given the task and the actions. Throws std::invalid_argument for lifelong
  // tasks the dispatcher refuses.
  WarehouseSim(std::shared_ptr<const GridMap> map, SimConfig config, int num_robots, uint64_t seed);

  // Starts an episode. Throws std::invalid_argument if the task has the wrong
  // number of robots, a node off the map, or shared starts or goals. Lifelong
  // sources other than free cells replace the task's goals with their own.
  void reset(const Task& task, uint64_t episode = 0);

  // One step; `actions` has one value per robot. Throws std::logic_error when
  // the episode is over and std::out_of_range for an action outside 0..4.
  void step(const uint8_t* actions);

  // Writes num_robots * kNumActions flags: 1 where the action is legal.
  // Wait is always legal; a done robot may only wait.
  void action_mask(uint8_t* out) const;

  bool over() const { return over_; }
  int t() const { return t_; }
  int num_robots() const { return n_; }
  const GridMap& map() const { return *map_; }
  const std::shared_ptr<const GridMap>& map_ptr() const { return map_; }
  const SimConfig& config() const { return config_; }

  const int32_t* positions() const { return pos_.data(); }
  const int32_t* goals() const { return goal_.data(); }
  // 1 for robots on their goal that are done (classic mode, stay rule; never
  // under the standard rule).
  const uint8_t* done() const { return done_.data(); }
  // Rewards of the last step, one per robot (reset() keeps them, so a
  // batch that resets finished episodes can still read them).
  const float* rewards() const { return reward_.data(); }
  // PIBT's priority of each robot: elapsed(i) + tie(i), kept up to date
  // after reset() and every step. The ties are drawn at each reset(), in
  // robot order, from a generator of their own (the lifelong goal draws are
  // not disturbed): Rng(derive_seed(seed, kTieStream)) of the constructor's
  // seed, advanced over the simulator's life, tie = (next() >> 40) * 2^-24
  // (exact in float, in [0, 1)). PibtStepper::reset(goals, seed, ties) runs
  // PIBT with them; its elapsed counts the step it plans, so it reads one
  // more than ours for a robot that has not reached a goal yet, which keeps
  // the order the same (a robot PIBT holds back from an unsafe goal, or whose
  // tie it redrew when the robot stalled, differs).
  const float* priority() const { return priority_.data(); }
  int32_t elapsed(int robot) const { return elapsed_[robot]; }
  float tie(int robot) const { return tie_[robot]; }
  static constexpr uint64_t kTieStream = 0x7469650000000001ULL;

  // Robot index on `node`, or -1.
  int robot_at(int node) const { return occ_[node]; }
  // Collisions prevented in the last step.
  int last_step_collisions() const { return last_collisions_; }
  // 1 for robots whose own move the last step blocked by a vertex or edge
  // conflict (the robots that took the collision reward); a robot held back
  // only by the cascade is not blocked.
  const uint8_t* last_step_blocked() const { return blocked_.data(); }

  // Metrics so far; final once over().
  const EpisodeMetrics& metrics() const { return metrics_; }

 private:
  void finish_arrival(int robot);
  bool idle(int robot) const { return goals_ && goals_->idle(robot); }
  void finalise_metrics();
  int count_walled_off();
  void update_priority();
  bool shaping() const { return config_.reward.progress != 0.0f; }
  // Progress shaping: robot i's distance table, refreshed when its goal changes
  // and, with progress_around_parked, after a step in which robots parked.
  int32_t* distances_of(int robot) { return dist_.data() + size_t(robot) * map_->num_nodes(); }
  void refresh_distances(int robot);
  bool around_parked() const {
    return shaping() && config_.reward.progress_around_parked && !standard();
  }
  bool charges_walls() const {
    return config_.reward.wall != 0.0f && !standard() && !config_.lifelong_goals;
  }
  void charge_walls();

  std::shared_ptr<const GridMap> map_;
  SimConfig config_;
  int n_;
  Rng rng_;
  Rng tie_rng_;  // the priority tie-breakers
  int t_ = 0;
  bool over_ = true;
  bool standard() const { return config_.goal_rule == GoalRule::kStandard; }
  int remaining_ = 0;  // robots not yet done (classic mode); off their goals (standard rule)
  int last_collisions_ = 0;
  int walled_ = 0;  // charges_walls(): robots walled off so far (never fewer later)
  EpisodeMetrics metrics_;

  // Per robot.
  std::vector<int32_t> pos_, goal_, target_, arrival_step_, moves_;
  std::vector<uint8_t> done_, stays_, blocked_;
  std::vector<uint8_t> on_goal_;  // standard rule: on its goal after the last step
  std::vector<float> reward_;
  std::vector<int32_t> elapsed_;  // steps since the last goal
  std::vector<float> tie_, priority_;
  std::vector<int32_t> worklist_;
  std::vector<int32_t> assigned_step_;  // lifelong: when each robot got its current goal
  std::vector<int32_t> dist_;           // progress shaping: num_robots x num_nodes, else empty
  std::vector<int32_t> bfs_queue_;      // scratch of refresh_distances and count_walled_off
  std::vector<int32_t> piece_;   // count_walled_off: component of each node, -1 on done robots
  std::vector<uint8_t> parked_;  // progress_around_parked: per node, a done robot rests there
  // Per node.
  std::vector<int32_t> occ_;       // robot on the node, -1 if none
  std::vector<int32_t> intended_;  // robots intending to end the step on the node
  std::vector<int32_t> claimant_;  // one of those robots (the unique one when intended_ == 1)
  std::vector<uint8_t> is_goal_;   // reset(): node is some robot's goal
  std::unique_ptr<GoalDispatcher> goals_;  // lifelong goals only
};

}  // namespace gp
