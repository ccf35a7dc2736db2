graphprox_library(graphprox_sim
  SOURCES warehouse_sim.cc goal_dispatcher.cc vec_sim.cc random_walk.cc episode_trace.cc
  DEPS graphprox_warehouse)
