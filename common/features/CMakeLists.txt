graphprox_library(graphprox_features
  SOURCES map_tensors.cc featuriser.cc parked_distances.cc hold_limits.cc
  DEPS graphprox_sim graphprox_planners)
