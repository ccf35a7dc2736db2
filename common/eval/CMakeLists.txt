graphprox_library(graphprox_eval
  SOURCES controller.cc random_controller.cc evaluation.cc
  DEPS graphprox_config graphprox_planners graphprox_sim)
