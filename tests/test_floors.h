#pragma once
// Small training-floor distributions for tests (config floors.*).

#include "config/training_config.h"

namespace gp::test {

inline TrainingFloorsConfig small_floors(int min_size, int max_size, double min_density,
                                         double max_density, int max_robots) {
  TrainingFloorsConfig c;
  c.min_size = min_size;
  c.max_size = max_size;
  c.min_density = min_density;
  c.max_density = max_density;
  c.max_robots = max_robots;
  return c;
}

}  // namespace gp::test
