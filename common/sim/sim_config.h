#pragma once
// Simulator settings; the defaults here are the documented defaults of the
// config fields in proto/config.proto (sim.*).

#include <memory>

#include "warehouse/goal_rule.h"
#include "warehouse/lifelong_tasks.h"

namespace gp {

struct RewardWeights {
  float step = -0.05f;      // each step a robot ends off its goal
  float goal = 1.0f;        // on arrival
  float collision = -0.5f;  // each step a robot's intended move took part in a conflict
  // Shortest-path progress shaping: progress * (d_before - d_after) each step,
  // d the BFS distance to the robot's goal; +progress per step closer,
  // -progress per step away, 0 for waiting. Over a successful episode it sums
  // to progress * (start distance), so it changes how fast credit arrives,
  // not which paths are best. 0 (the default) turns it off.
  float progress = 0.0f;
  // Measures that distance around robots parked on their goals (done robots
  // are obstacles to the others), so a detour around a parked robot is not
  // penalised as a step away. Where parked robots wall a robot off from its
  // goal, the plain map distance is used. Off by default.
  bool progress_around_parked = false;
  // Stay rule, one-shot goals: paid once for each robot that a step's
  // arrivals wall off from its goal for good (no path left around the done
  // robots), shared equally by the robots that arrived in that step. The
  // robot that parks learns what its arrival costs the ones it shuts out (at
  // -goal, the goal reward they can no longer earn). 0 (the default) turns
  // it off.
  float wall = 0.0f;
};

struct SimConfig {
  int max_steps = 500;
  bool lifelong_goals = false;
  // With lifelong goals, where they come from (sim/goal_dispatcher.h); null
  // means uniform free cells.
  std::shared_ptr<const LifelongTasks> lifelong_tasks;
  GoalRule goal_rule = GoalRule::kStay;
  RewardWeights reward;
};

}  // namespace gp
