# The run config: parsed with the place of every field kept (field_locator),
# protobuf's syntax errors explained (parse_error, text_scan), then one loader
# per section (sections.h) into a RunSetup. No Cyclone DDS: the transport's
# settings come from common/transport_settings.
graphprox_library(graphprox_config
  SOURCES run_config.cc field_locator.cc field_checks.cc count_ranges.cc parse_error.cc
          text_scan.cc map_section.cc sim_section.cc planner_section.cc eval_section.cc
          transport_section.cc security_section.cc training_sections.cc floors_section.cc
          model_section.cc
  DEPS graphprox_modelspec graphprox_sim graphprox_planners graphprox_warehouse
       graphprox_transport_settings graphprox_proto)
