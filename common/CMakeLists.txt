# Everything actors and learner share. Each subfolder is one library target;
# dependencies point one way: util <- warehouse <- {sim, planners} <- config <- eval,
# {sim, planners} <- features (the model inputs) <- modelspec (which model, its
# settings) <- config, and modelspec <- model (LibTorch, top-level CMakeLists);
# util <- transport_settings (plain data, no DDS) <- {config, transport (Cyclone DDS)};
# sim <- viz (SVG pictures), warehouse <- floors (training floors, with the
# wire proto). Only transport links Cyclone DDS.
function(graphprox_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/common)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  graphprox_warnings(${name})
endfunction()

add_subdirectory(util)
add_subdirectory(transport_settings)
add_subdirectory(transport)
add_subdirectory(warehouse)
add_subdirectory(sim)
add_subdirectory(planners)
add_subdirectory(features)
add_subdirectory(modelspec)
add_subdirectory(config)
add_subdirectory(floors)
add_subdirectory(eval)
add_subdirectory(viz)

# The whole of common/, for the services and the command line.
add_library(graphprox_common INTERFACE)
target_link_libraries(graphprox_common INTERFACE graphprox_eval graphprox_config graphprox_modelspec
                                                 graphprox_features graphprox_planners graphprox_sim
                                                 graphprox_warehouse graphprox_floors graphprox_transport
                                                 graphprox_transport_settings graphprox_viz graphprox_util)
