#pragma once
// What one finished episode measured. The definitions (docs/design.md,
// "Metric definitions") are the same for every learned or classical method.

#include <cstdint>
#include <limits>
#include <vector>

namespace gp {

struct EpisodeMetrics {
  uint64_t episode = 0;  // the task index this episode ran
  int robots = 0;
  int steps = 0;      // steps taken before the episode ended
  int max_steps = 0;  // the time limit it ran under
  int arrived = 0;    // robots on their goal at the end
  // Step at which the last robot arrived; max_steps if some never did.
  int makespan = 0;
  // Sum over robots of the arrival step (max_steps for those that never
  // arrived). A robot that starts on its goal costs 0.
  int64_t sum_of_costs = 0;
  // Prevented conflicts among intended moves (see WarehouseSim::step).
  int64_t vertex_collisions = 0;
  int64_t edge_collisions = 0;
  // Moves (not waits) made by the robots that arrived.
  int64_t moves_of_arrived = 0;
  // Actions that tried to leave the map or enter an obstacle (executed as wait).
  int64_t illegal_actions = 0;
  // Stay rule, one-shot goals: robots not on their goal at the end that no
  // path could take there any more, around the robots done on their goals
  // (walled off for good; the other stragglers were slow or deadlocked).
  // 0 under the standard rule and in lifelong mode, where no robot parks
  // for good.
  int walled_off = 0;
  // Lifelong mode: goals reached (each robot gets a new goal on arrival),
  // and for each, in the order reached, the steps from its assignment (the
  // episode's start or the robot's previous arrival) to its arrival.
  int64_t goals_reached = 0;
  std::vector<int32_t> service_times;
  // Lifelong: tasks finished; a queued task of several errands (a Robot
  // Runners task) counts once, at its last; otherwise equal to goals_reached.
  int64_t tasks_finished = 0;

  int64_t collisions() const { return vertex_collisions + edge_collisions; }
  // Percent of robots on their goal at the end (the paper's success rate).
  double success_rate() const { return robots ? 100.0 * arrived / robots : 0.0; }
  bool all_arrived() const { return arrived == robots; }
  // Lifelong: goals reached per step; NaN before the first step.
  double throughput() const {
    return steps ? static_cast<double>(goals_reached) / steps
                 : std::numeric_limits<double>::quiet_NaN();
  }
  // Prevented conflicts per robot per step; NaN before the first step.
  double collisions_per_robot_step() const {
    return steps && robots
               ? static_cast<double>(collisions()) / (static_cast<double>(steps) * robots)
               : std::numeric_limits<double>::quiet_NaN();
  }
  // Mean moves per arrived robot; NaN when none arrived.
  double avg_path_length() const {
    return arrived ? static_cast<double>(moves_of_arrived) / arrived
                   : std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace gp
