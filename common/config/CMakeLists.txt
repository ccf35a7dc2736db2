graphprox_library(graphprox_config SOURCES run_config.cc DEPS graphprox_modelspec graphprox_sim
                      graphprox_planners graphprox_warehouse graphprox_transport graphprox_proto)
