graphprox_library(graphprox_planners
  SOURCES distance_table.cc plan.cc plan_validator.cc pibt.cc pibt_rules.cc pibt_planner.cc
          cbs.cc cbs_constraints.cc cbs_conflicts.cc cbs_low_level.cc lacam.cc scatter_paths.cc plan_refiner.cc
          prioritized.cc space_time_search.cc
  DEPS graphprox_warehouse)
