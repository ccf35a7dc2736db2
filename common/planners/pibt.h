#pragma once
// PIBT, Priority Inheritance with Backtracking: K. Okumura, M. Machida,
// X. Défago, Y. Tamura, "Priority Inheritance with Backtracking for Iterative
// Multi-agent Path Finding", IJCAI 2019, and Artificial Intelligence 310
// (2022) 103752.
//
// One step at a time: robots decide in order of priority (elapsed steps since
// the robot last reached a goal, plus a seeded tie-breaker in [0, 1)); each
// tries its neighbours and its own node in order of BFS distance to its goal
// (random tie-breaking), reserving the first free one. A robot that wants the
// node of a robot that has not decided yet passes its priority on to it
// (inheritance); if that robot finds no node, the asker tries its next
// candidate (backtracking). The result never has two robots on one node nor
// two robots swapping along an edge.
//
// Our simulator differs from textbook MAPF in one rule: a robot that reaches
// its goal is done and never moves again. Done robots wall off corridors and
// make dead ends, and a robot can never pass its own goal. So, here:
//  * Done robots are static obstacles, never pushed.
//  * Every robot's distance table stays exact around the done robots: when a
//    robot becomes done, each table in which its node carried shortest paths
//    is repaired incrementally (only nodes whose distance grows are
//    recomputed), so robots never head for a route a done robot has closed.
//  * A robot does not step onto its goal while that would cut another robot
//    off from its goal (its goal is a cut vertex of the floor minus done and
//    arriving robots, and the components say so), nor while it would turn a
//    corridor into a dead end whose robots could then no longer all finish
//    (their order along it does not fit their goals). A robot within three
//    steps of such a goal yields until the goal is safe: it counts as having
//    reached a goal, so its priority drops (as textbook PIBT does with robots
//    resting on their goals), and when pushed it only moves away from its
//    goal. A robot whose push failed because a yielding robot could not
//    make way (directly or further down the chain) backs off instead of
//    waiting, and pulls a yielding robot it pushed directly into its old node.
//  * Ties are redrawn for robots that stall. In a one-shot episode every
//    robot off its goal has the same elapsed time, so the tie-breakers alone
//    order them, for the whole episode; in a 1-wide corridor, trains of
//    robots heading both ways then shuttle back and forth for good (the
//    highest one pushes the train, a lower one pushes it back). A robot that
//    has not come closer to its goal (by its current table) for 16 steps
//    draws a new tie-breaker, and again every 16 steps while it stays stuck.
//    The number was chosen on the validation floors; what both rules gain is
//    measured in RESULTS.md's notes ("PIBT in 1-wide corridors",
//    deploy/seed_sweep.sh).
//  * Swap emulation, after the PIBT of LaCAM3 (K. Okumura, "Engineering
//    LaCAM*: Towards Real-Time, Large-Scale, and Near-Optimal Multi-Agent
//    Pathfinding", AAMAS 2024): when pushing the robot on our best node would
//    only shove it into a dead end, we back away along the corridor and pull
//    it after us until a side way lets the two pass.
// Like PIBT itself this is not complete: robots can still deadlock, mostly in
// 1-wide corridors at high density. PibtPlanner therefore retries a failed
// roll-out with other seeds; the online PibtController cannot.
//
// Lifelong goals (no done robots, goals that change) work as well: a changed
// goal resets the robot's elapsed time.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "planners/distance_table.h"
#include "planners/planner.h"
#include "util/rng.h"
#include "warehouse/grid_map.h"

namespace gp {

// When PibtStepper::held() lets go of a robot PIBT still holds back from its
// goal: once past every limit set (0 turns one off; with none set, never).
// With both, a hold lasts for the patience, and beyond it as long as the
// robot it protects keeps coming closer.
struct HoldLimits {
  // Steps in a row the robot has been held back.
  int patience = 0;
  // Steps since the robot it protects last came closer to its own goal than
  // it had been since its table last changed (of the robots its goal would
  // wall off, the one that did so most recently; shuffling back and forth
  // is no progress): a hold that no longer lets a robot through is let go,
  // however long the floor makes the wait for one that does.
  int protected_stall = 0;
  // With a limit set: let go only a robot that stands in the way of the
  // robot it protects (that robot's every route to its goal passes the held
  // robot's cell), where waiting on cannot let it through; any other hold
  // lasts as long as PIBT's.
  bool only_in_the_way = false;
  // With a limit set: let go only a robot with no move left but onto its
  // goal (every other neighbour of its node is a wall, a done robot or a
  // robot standing there now), where waiting on cannot make way; any other
  // hold lasts as long as PIBT's. With only_in_the_way as well, both must
  // hold.
  bool only_when_trapped = false;

  bool past_patience(int held_for) const {
    return patience > 0 ? held_for > patience : protected_stall > 0;
  }
  bool past_stall(int waited) const {
    return protected_stall > 0 ? waited > protected_stall : patience > 0;
  }
};

// Computes the next node of every robot for one step. Allocates in the
// constructor, in reset() (tables of goals not seen before), once per robot
// the first time its table needs a repair, and for a lifelong goal not seen
// before; otherwise step() allocates nothing. Not thread-safe.
class PibtStepper {
 public:
  PibtStepper(std::shared_ptr<const GridMap> map, int num_robots);

  // Starts an episode: elapsed times to zero, tie-breakers drawn from `seed`,
  // distance tables for `goals` (num_robots entries) computed or reused.
  void reset(const int32_t* goals, uint64_t seed);
  // The same, then robot i's tie-breaker set to ties[i] (in [0, 1)), e.g. a
  // WarehouseSim's (WarehouseSim::tie), so that a policy reading the
  // simulator's priorities sees the order this expert uses. `seed` still
  // drives the tie-breaking among equally good nodes, and the generator is
  // advanced as in the seeded reset: given the ties the seeded reset would
  // draw, both make the same choices.
  void reset(const int32_t* goals, uint64_t seed, const float* ties);

  // Writes next[i] for every robot: a node equal or adjacent to
  // positions[i]; robots with done[i] != 0 stay. Positions must be distinct;
  // a done robot must stay done. Goals may differ from the last call
  // (lifelong goals).
  void step(const int32_t* positions, const int32_t* goals, const uint8_t* done, int32_t* next);
  // The first part of step(), on its own: the tables follow new goals, and
  // robots newly done become obstacles. A caller that reads distances() for
  // the step about to be planned calls it first; the next step(), which must
  // get the same positions, goals and done, then skips it.
  void update_tables(const int32_t* positions, const int32_t* goals, const uint8_t* done);
  // The second part: update_tables() when it has not run, then every robot's
  // priority for the step about to be planned (elapsed, holds, redrawn ties,
  // the order), for a caller that reads priorities() before the step is
  // planned (a policy that reads PIBT's priorities as inputs). Both parts
  // run once per step: calling them again before step(), which must get the
  // same positions, goals and done, does nothing, and step() skips them. A
  // caller that only wants the priorities still calls step() for every
  // state, so that they follow the robots as PIBT's own would.
  void update_priorities(const int32_t* positions, const int32_t* goals, const uint8_t* done);
  // For the following step() calls: robot i still tries its moves in
  // increasing distance to its goal, but among moves of equal distance in
  // decreasing preference[i * kNumActions + a] (a the action leading there;
  // values in [0, 1], e.g. a policy's probabilities) instead of at random.
  // The rest of PIBT is unchanged (priorities, inheritance, the goal rule,
  // swaps; a pushed robot that yields still backs away from its goal). Why
  // not the preference alone: a top-priority robot that prefers to wait
  // stalls PIBT (with a learned policy's ranking alone, 51 % of 300 robots
  // arrived on the MovingAI warehouse). The array must stay valid until the
  // next call; nullptr restores random tie-breaking.
  void set_preferences(const float* preference) { preference_ = preference; }

  int num_robots() const { return n_; }
  const GridMap& map() const { return *map_; }
  // Robot i's tie-breaker this episode, and its priority (elapsed + tie) as
  // of the last step() or update_priorities(): elapsed counts the step being
  // planned (1 in the first step for a robot off its goal; 0 on a new goal,
  // on the goal, or while held back).
  double tie(int robot) const { return tie_[robot]; }
  // True once robot i's tie-breaker was redrawn because it stalled (above):
  // from then on its order is no longer the one reset() was given.
  bool tie_redrawn(int robot) const { return redrawn_[robot] != 0; }
  double priority(int robot) const { return priority_[robot]; }
  // Every robot's priority as float (WarehouseSim::priority's type); the
  // array lives as long as the stepper.
  const float* priorities() const { return float_priority_.data(); }
  // Robot i's distances to its goal around the done robots of the last step,
  // or of the last update_tables() (kUnreachable where they wall it off;
  // values on done robots' nodes are meaningless).
  const int32_t* distances(int robot) const { return dist_[robot]; }
  // All of them: distance_tables()[i] == distances(i).
  const int32_t* const* distance_tables() const { return dist_.data(); }
  // True while robot i is held back from its goal (see above).
  bool yielding(int robot) const { return yielding_[robot] != 0; }
  // While robot i is held back: the robot its goal would wall off that
  // HoldLimits::protected_stall watches (-1 otherwise). Valid after
  // update_priorities(), until step().
  int protects(int robot) const { return yielding_[robot] ? protects_[robot] : -1; }
  // For held(), kept across reset(): when a robot PIBT holds back no longer
  // counts as held there (until PIBT lets it go and holds it anew). PIBT's
  // own moves do not change.
  void set_hold_limits(HoldLimits limits);
  // Every robot's flag as of the last step() or update_priorities(): held
  // back from its goal, within the hold limits (FeatureSpec::hold_unsafe_goals
  // reads them); the array lives as long as the stepper. Done robots' flags
  // are not meaningful.
  const uint8_t* held() const { return held_.data(); }
  // Arrivals decided one robot at a time, by a policy that moves the robots
  // itself once this stepper has planned the same state (step()): the goal
  // rule above tests one arrival against the done robots, so two robots it
  // lets arrive in the same step can still wall a third off between them
  // (FeatureSpec::hold_joint_arrivals). begin_arrivals() forgets earlier
  // arrivals; `positions`, the state step() planned, must stay valid until
  // end_arrivals().
  void begin_arrivals(const int32_t* positions);
  // False when robot i stepping onto its goal now would cut another robot
  // off from its goal only because of the arrivals noted so far. A robot the
  // goal rule holds back on its own (yielding) gets true: its hold and the
  // hold limits decide for it, not the others' arrivals.
  bool arrival_fits(int i);
  // Robot i steps onto its goal this step.
  void note_arrival(int i);
  void end_arrivals();
  // This episode: table repairs around new done robots, and robot-steps in
  // which a robot was held back from its goal.
  int64_t repairs() const { return repairs_; }
  int64_t holds() const { return holds_; }

 private:
  bool plan_robot(int i, int parent);
  bool swap_required(int i, int k) const;
  bool swap_possible(int i, int k) const;
  void pull(int k, int p);
  // pibt_rules.cc: the goal rule.
  void add_obstacle(int node);
  void repair(int i, int node);
  bool goal_is_safe(int i);
  int stub_blocks(int i, int from);
  int split_at(int cut, const int* nb, int m);
  bool stands_in_the_way(int i, int k);
  bool trapped(int i) const;
  int piece_of(int u) const;

  std::shared_ptr<const GridMap> map_;
  int n_;
  DistanceCache cache_;
  Rng rng_;
  int64_t repairs_ = 0, holds_ = 0;
  HoldLimits hold_limits_;
  int step_ = 0;
  bool tables_updated_ = false;      // update_tables() ran for the coming step()
  bool priorities_updated_ = false;  // update_priorities() ran for the coming step()
  bool choosing_protected_ = false;  // goal_is_safe picks protects_ among all cut off
  bool failed_on_yield_ = false;     // the last failed plan_robot() was stopped by a yielding robot

  // Per robot.
  std::vector<int32_t> goal_;                 // goal of the current table
  std::vector<const int32_t*> dist_;          // table in use: the cache's or own_
  std::vector<std::vector<int32_t>> own_;     // repaired copies
  std::vector<uint8_t> owns_;                 // dist_ points into own_
  std::vector<uint8_t> was_done_;             // done in the previous step
  std::vector<int32_t> newly_done_;           // done since the previous step
  std::vector<uint8_t> new_goal_;             // the goal changed this step
  std::vector<uint8_t> yielding_;             // held back: its goal is not safe yet
  std::vector<int32_t> held_for_;             // steps in a row held back
  std::vector<uint8_t> held_;                 // held back within the hold limits
  std::vector<int32_t> elapsed_;              // steps since the last goal
  std::vector<double> tie_;                   // tie-breaker in [0, 1)
  std::vector<int32_t> best_, stall_;         // closest to the goal yet; steps since
  std::vector<int32_t> closest_, waiting_;    // closest since the table changed; steps since
  std::vector<uint8_t> retabled_;             // the table was repaired since the last step
  std::vector<uint8_t> redrawn_;              // the tie was redrawn this episode
  std::vector<double> priority_;              // elapsed + tie-breaker
  std::vector<float> float_priority_;         // the same as float
  std::vector<int32_t> order_;                // robots not done, by priority
  std::vector<int32_t> safe_step_, safe_at_;  // goal_is_safe cache: step, arrivals
  std::vector<uint8_t> safe_;
  std::vector<int32_t> protects_;      // when not safe: a robot the goal would wall off, or -1
  const float* preference_ = nullptr;  // see set_preferences
  const int32_t* pos_ = nullptr;       // the current step's positions
  int32_t* next_ = nullptr;            // the current step's output
  // Per node.
  std::vector<int32_t> occ_now_, occ_next_;
  std::vector<int32_t> goal_owner_;  // robot whose goal the node is, or -1
  std::vector<uint8_t> blocked_;     // a done robot stands here
  std::vector<uint8_t> arriving_;    // a robot steps onto its goal here this step
  std::vector<int32_t> arrivals_;    // those nodes
  std::vector<uint8_t> affected_;    // repair scratch
  std::vector<int32_t> label_;       // split_at: front that reached the node
  int32_t next_label_ = 0, label_base_ = 0;
  int piece_[kNumActions] = {}, big_piece_ = -1;  // split_at: merged fronts
  std::vector<int32_t> fronts_[kNumActions];      // split_at: BFS queues
  size_t heads_[kNumActions] = {};
  std::vector<int32_t> stub_index_, stub_;  // corridor scratch of stub_blocks
  std::vector<int32_t> queue_;              // BFS scratch
  std::vector<int32_t> way_seen_;           // stands_in_the_way: stamp per node
  int32_t way_stamp_ = 0;
  std::vector<std::pair<int32_t, int32_t>> seeds_;  // repair scratch (distance, node)
  std::vector<int32_t> fifo_;                       // repair scratch
};

// PIBT rolled out step by step until every robot is on its goal. A roll-out
// fails at limits.max_steps steps or when no robot arrived for
// max(100, 2 * (width + height)) steps (a deadlock); it is then retried with
// a seed derived from the planner's, up to `attempts` roll-outs in all.
// solved = false, with the reason in message, when none succeeded or the time
// limit ended the search (then timed_out = true); the plan is then the
// partial plan of the roll-out that brought the most robots home.
// nodes_expanded counts steps over all roll-outs. Throws
// std::invalid_argument for a malformed task (sizes, nodes off the map,
// shared starts or goals).
class PibtPlanner final : public Planner {
 public:
  // `seed` drives the tie-breaking; `attempts` >= 1 roll-outs at most (1 is
  // plain PIBT). Throws std::invalid_argument for attempts < 1.
  explicit PibtPlanner(uint64_t seed = 0, int attempts = 8);
  std::string name() const override { return "pibt"; }
  PlanResult solve(std::shared_ptr<const GridMap> map, const Task& task,
                   const PlannerLimits& limits) override;

 private:
  struct Rollout {
    Plan plan;
    int arrived = 0;
    int steps = 0;
    bool timed_out = false;
    std::string end;  // why it stopped short
  };
  Rollout roll_out(PibtStepper& pibt, const Task& task, const PlannerLimits& limits, uint64_t seed,
                   const std::function<double()>& seconds) const;

  uint64_t seed_;
  int attempts_;
};

}  // namespace gp
