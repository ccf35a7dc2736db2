graphprox_library(graphprox_config
  SOURCES run_config.cc count_ranges.cc parse_error.cc text_scan.cc
  DEPS graphprox_modelspec graphprox_sim graphprox_planners graphprox_warehouse
       graphprox_transport_settings graphprox_proto)
