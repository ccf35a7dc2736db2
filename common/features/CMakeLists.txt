graphprox_library(graphprox_features
  SOURCES map_tensors.cc featuriser.cc
  DEPS graphprox_sim graphprox_planners)
