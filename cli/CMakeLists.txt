# The `graphprox` command line: subcommands in a library, main on top.
add_library(graphprox_cli STATIC check_command.cc eval_command.cc plan_command.cc render_command.cc bench_command.cc methods.cc
                               bench_planners.cc bench_transport.cc monitor_command.cc monitor_view.cc output_file.cc progress.cc setup_flags.cc
                               train_command.cc package_command.cc report_command.cc
                               plot_command.cc training_log.cc)
target_include_directories(graphprox_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_cli PUBLIC graphprox_common CLI11::CLI11)
graphprox_warnings(graphprox_cli)
if(GRAPHPROX_WITH_TORCH)
  # The commands that run a network: export, bench model, the learned methods.
  target_sources(graphprox_cli PRIVATE export_command.cc bench_model.cc bench_learner.cc
                                       chunk_publisher.cc bench_service.cc status_log.cc)
  # bench learner runs the rollout and the learner's PPO and receive path in-process.
  target_link_libraries(graphprox_cli PUBLIC graphprox_policy graphprox_actor graphprox_learner)
  target_compile_definitions(graphprox_cli PUBLIC GRAPHPROX_WITH_TORCH)
  target_compile_definitions(graphprox_cli PRIVATE GRAPHPROX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_executable(graphprox main.cc)
target_link_libraries(graphprox PRIVATE graphprox_cli)
graphprox_warnings(graphprox)
if(GRAPHPROX_WITH_TORCH)
  # `graphprox train` starts these from its own folder.
  add_dependencies(graphprox graphprox-learner graphprox-actor)
endif()
