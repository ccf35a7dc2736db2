include(GoogleTest)

# One GoogleTest binary per unit. Tests find the benchmark data and the
# binaries through compile definitions, so they run from any folder.
function(graphprox_test name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main GTest::gmock)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    GRAPHPROX_DATA_DIR="${GRAPHPROX_DATA_DIR}"
    GRAPHPROX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRAPHPROX_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  graphprox_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

graphprox_test(util_test DEPS graphprox_util)
graphprox_test(atomic_file_test DEPS graphprox_util)
graphprox_test(child_process_test DEPS graphprox_util)
graphprox_test(proto_json_test DEPS graphprox_util graphprox_proto)
graphprox_test(grid_map_test DEPS graphprox_warehouse)
graphprox_test(movingai_test DEPS graphprox_warehouse)
graphprox_test(warehouse_generator_test DEPS graphprox_warehouse)
graphprox_test(tasks_test DEPS graphprox_warehouse)
graphprox_test(sim_rules_test DEPS graphprox_sim)
graphprox_test(sim_conformance_test DEPS graphprox_sim)
graphprox_test(vec_sim_test DEPS graphprox_sim)
graphprox_test(run_config_test DEPS graphprox_config)
graphprox_test(evaluation_test DEPS graphprox_eval)
graphprox_test(cli_test DEPS graphprox_util)
add_dependencies(cli_test graphprox)

graphprox_test(cbs_test DEPS graphprox_planners graphprox_sim)

graphprox_test(plan_test DEPS graphprox_planners)
graphprox_test(plan_validator_test DEPS graphprox_planners)
graphprox_test(pibt_test DEPS graphprox_eval)
graphprox_test(greedy_test DEPS graphprox_eval)
graphprox_test(featuriser_test DEPS graphprox_features)

if(GRAPHPROX_WITH_TORCH)
  graphprox_test(graphprox_net_test DEPS graphprox_model)
  graphprox_test(policy_weights_test DEPS graphprox_model)
  graphprox_test(mappo_cnn_test DEPS graphprox_model graphprox_config)
  graphprox_test(policy_file_test DEPS graphprox_model)
  graphprox_test(learned_controller_test DEPS graphprox_policy)
  graphprox_test(export_test DEPS graphprox_util)
  add_dependencies(export_test graphprox)
endif()
