graphprox_library(graphprox_eval
  SOURCES controller.cc method_registry.cc classical_methods.cc random_controller.cc
          evaluation.cc planner_controller.cc greedy_controller.cc pibt_controller.cc
          conflict_shield.cc
  DEPS graphprox_config graphprox_planners graphprox_sim)
