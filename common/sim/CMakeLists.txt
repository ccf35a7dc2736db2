graphprox_library(graphprox_sim
  SOURCES warehouse_sim.cc vec_sim.cc random_walk.cc
  DEPS graphprox_warehouse)
