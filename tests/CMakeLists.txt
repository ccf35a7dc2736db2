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
graphprox_test(floor_families_test DEPS graphprox_warehouse)
graphprox_test(tasks_test DEPS graphprox_warehouse)
graphprox_test(episode_floors_test DEPS graphprox_floors)
graphprox_test(sim_rules_test DEPS graphprox_sim)
graphprox_test(sim_conformance_test DEPS graphprox_sim)
graphprox_test(vec_sim_test DEPS graphprox_sim)
graphprox_test(run_config_test DEPS graphprox_config)
graphprox_test(config_errors_test DEPS graphprox_config)
graphprox_test(evaluation_test DEPS graphprox_eval)
graphprox_test(lifelong_metrics_test DEPS graphprox_eval)
graphprox_test(lifelong_tasks_test DEPS graphprox_eval)
graphprox_test(episode_svg_test DEPS graphprox_viz)
graphprox_test(cli_test DEPS graphprox_util)
graphprox_test(monitor_view_test DEPS graphprox_cli)
graphprox_test(progress_test DEPS graphprox_cli)
add_dependencies(cli_test graphprox)
graphprox_test(check_command_test DEPS graphprox_util)
add_dependencies(check_command_test graphprox)
graphprox_test(cli_conventions_test DEPS graphprox_util)
add_dependencies(cli_conventions_test graphprox)
graphprox_test(curve_plot_test DEPS graphprox_viz)
graphprox_test(training_log_test DEPS graphprox_cli)
graphprox_test(plot_cli_test DEPS graphprox_util)
if(GRAPHPROX_WITH_TORCH)
  target_compile_definitions(plot_cli_test PRIVATE GRAPHPROX_WITH_TORCH)
endif()
add_dependencies(plot_cli_test graphprox)
# graphprox plan against the independent checker deploy/check_plan.py.
graphprox_test(plan_check_test DEPS graphprox_util)
add_dependencies(plan_check_test graphprox)

graphprox_test(cbs_test DEPS graphprox_planners graphprox_sim)
graphprox_test(lacam_test DEPS graphprox_planners graphprox_sim)
graphprox_test(prioritized_test DEPS graphprox_planners graphprox_sim)
graphprox_test(plan_refiner_test DEPS graphprox_planners graphprox_sim)

graphprox_test(plan_test DEPS graphprox_planners)
graphprox_test(plan_validator_test DEPS graphprox_planners)
graphprox_test(pibt_test DEPS graphprox_eval graphprox_features)
# Every method of cli/methods.h through the same checks.
graphprox_test(controller_conformance_test DEPS graphprox_cli)
graphprox_test(greedy_test DEPS graphprox_eval)
graphprox_test(conflict_shield_test DEPS graphprox_eval)
graphprox_test(featuriser_test DEPS graphprox_features)

# Transport: the validator alone, then real DDS with a peer process.
graphprox_test(envelope_validator_test DEPS graphprox_transport)
graphprox_test(drop_reason_test DEPS graphprox_transport)
add_executable(transport_peer transport_peer.cc)
target_link_libraries(transport_peer PRIVATE graphprox_transport CLI11::CLI11)
set_target_properties(transport_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
graphprox_warnings(transport_peer)
graphprox_test(transport_test DEPS graphprox_transport)
target_compile_definitions(transport_test PRIVATE TRANSPORT_PEER="$<TARGET_FILE:transport_peer>")
add_dependencies(transport_test transport_peer)

if(GRAPHPROX_WITH_TORCH)
  graphprox_test(pickle_scan_test DEPS graphprox_model)
  graphprox_test(graphprox_net_test DEPS graphprox_model)
  # Every model of model/model_registry.h through the same checks.
  graphprox_test(actor_critic_conformance_test DEPS graphprox_model)
  graphprox_test(policy_weights_test DEPS graphprox_model)
  graphprox_test(policy_file_test DEPS graphprox_model)
  graphprox_test(learned_controller_test DEPS graphprox_policy)
  graphprox_test(export_test DEPS graphprox_model)
  add_dependencies(export_test graphprox)
  graphprox_test(damaged_policy_test DEPS graphprox_model)
  add_dependencies(damaged_policy_test graphprox)
  # The Python featuriser and policy (deploy/python) against the C++ ones on
  # scenes of a real episode that dump_scenes writes.
  add_executable(dump_scenes dump_scenes.cc)
  target_link_libraries(dump_scenes PRIVATE graphprox_policy CLI11::CLI11)
  set_target_properties(dump_scenes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  graphprox_warnings(dump_scenes)
  add_test(NAME python_policy_test
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python_policy_test.py
      $<TARGET_FILE:dump_scenes> ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/graphprox ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_policy_test PROPERTIES TIMEOUT 600)
  graphprox_test(mappo_cnn_test DEPS graphprox_model graphprox_config)
endif()

graphprox_test(gae_test DEPS graphprox_learner)
graphprox_test(value_norm_test DEPS graphprox_learner)
graphprox_test(chunk_validator_test DEPS graphprox_learner)
graphprox_test(chunk_ingest_test DEPS graphprox_learner)
graphprox_test(rollout_batch_test DEPS graphprox_learner)
graphprox_test(ingest_queue_test DEPS graphprox_learner)
graphprox_test(episode_window_test DEPS graphprox_learner)
graphprox_test(rival_learners_test DEPS graphprox_learner)
graphprox_test(checkpoint_store_test DEPS graphprox_learner)
graphprox_test(learning_rate_test DEPS graphprox_learner)
graphprox_test(actor_roster_test DEPS graphprox_learner)
graphprox_test(run_end_test DEPS graphprox_learner)
if(GRAPHPROX_WITH_TORCH)
  graphprox_test(rollout_worker_test DEPS graphprox_actor graphprox_learner)
  graphprox_test(ppo_trainer_test DEPS graphprox_actor graphprox_learner)
  graphprox_test(learner_ranks_test DEPS graphprox_actor graphprox_learner)
  graphprox_test(learning_test DEPS graphprox_actor graphprox_learner)
  graphprox_test(training_e2e_test DEPS graphprox_util)
  add_dependencies(training_e2e_test graphprox graphprox-learner graphprox-actor)
  graphprox_test(train_launcher_test DEPS graphprox_util)
  add_dependencies(train_launcher_test graphprox graphprox-learner graphprox-actor)
  graphprox_test(fault_tolerance_test DEPS graphprox_transport)
  add_dependencies(fault_tolerance_test graphprox graphprox-learner graphprox-actor)
  add_executable(wire_attacker wire_attacker.cc)
  target_link_libraries(wire_attacker PRIVATE graphprox_config graphprox_transport CLI11::CLI11)
  set_target_properties(wire_attacker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  graphprox_warnings(wire_attacker)
  graphprox_test(wire_input_test DEPS graphprox_transport)
  target_compile_definitions(wire_input_test PRIVATE WIRE_ATTACKER="$<TARGET_FILE:wire_attacker>")
  add_dependencies(wire_input_test wire_attacker graphprox-learner graphprox-actor)
  graphprox_test(service_bench_test DEPS graphprox_util)
  add_dependencies(service_bench_test graphprox)
  graphprox_test(security_test DEPS graphprox_util)
  target_compile_definitions(security_test PRIVATE TRANSPORT_PEER="$<TARGET_FILE:transport_peer>")
  add_dependencies(security_test graphprox graphprox-learner graphprox-actor transport_peer)
  graphprox_test(committed_policies_test DEPS graphprox_util)
  add_dependencies(committed_policies_test graphprox)
endif()

# The multi-host deploy scripts in dry-run mode (no hosts needed).
add_test(NAME deploy_dry_run_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy_dry_run_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy_dry_run_test PROPERTIES TIMEOUT 60 LABELS "multihost")

# The layout rules (which folder includes which, which target reaches which
# through its links; tables at the top of the script), on this build's link
# graph from `cmake --graphviz`.
add_test(NAME layout_rules_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layout_rules_test.py
    ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND})
set_tests_properties(layout_rules_test PROPERTIES TIMEOUT 120 LABELS "layout")

# The README's configuration reference is current with proto/config.proto
# and every field a config can reach has a comment there (no build needed;
# fix with /usr/bin/python3 tools/config_reference.py), and the script's own
# proto parser on an inline proto.
add_test(NAME config_reference_test
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/config_reference.py --check)
add_test(NAME config_reference_self_test
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/config_reference.py --self-test)
set_tests_properties(config_reference_test config_reference_self_test PROPERTIES
  TIMEOUT 30 LABELS "docs")
# The validation rule's arithmetic (tools/validate_stage.py; the runs
# themselves are minutes of evaluation and stay out of the suite).
add_test(NAME validate_stage_self_test
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/validate_stage.py --self-test)
set_tests_properties(validate_stage_self_test PROPERTIES TIMEOUT 30 LABELS "docs")

# Several hosts as network namespaces joined by a bridge (needs root; exits 77,
# skipped, where namespaces cannot be made). A bash script against the built
# learner and actor.
if(GRAPHPROX_WITH_TORCH)
  add_test(NAME multihost_netns_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_netns_test.sh
      ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  set_tests_properties(multihost_netns_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS "multihost;e2e")
  # The same hosts, started, stopped and collected by deploy/launch_hosts.sh
  # (ssh and scp replaced by stand-ins that enter the namespaces).
  add_test(NAME multihost_launcher_netns_test
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_netns_test.sh
      ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} --via-launcher)
  set_tests_properties(multihost_launcher_netns_test PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS "multihost;e2e")
endif()
