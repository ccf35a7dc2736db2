#pragma once
// Simulator settings; the defaults here are the documented defaults of the
// config fields in proto/graphprox.proto (sim.*).

namespace gp {

struct RewardWeights {
  float step = -0.05f;      // each step a robot ends off its goal
  float goal = 1.0f;        // on arrival
  float collision = -0.5f;  // each step a robot's intended move took part in a conflict
};

struct SimConfig {
  int max_steps = 500;
  bool lifelong_goals = false;
  RewardWeights reward;
};

}  // namespace gp
