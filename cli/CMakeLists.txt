# The `graphprox` command line: subcommands in a library, main on top. It
# depends on common/ only; `graphprox bench` runs graphprox-bench (bench/).
add_library(graphprox_cli STATIC command_line.cc check_command.cc eval_command.cc plan_command.cc
                               render_command.cc bench_launcher.cc methods.cc
                               monitor_command.cc monitor_view.cc output_file.cc progress.cc
                               setup_flags.cc train_command.cc package_command.cc
                               report_command.cc plot_command.cc training_log.cc)
target_include_directories(graphprox_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_cli PUBLIC graphprox_common CLI11::CLI11)
target_compile_definitions(graphprox_cli PRIVATE GRAPHPROX_POLICY_DIR="${GRAPHPROX_POLICY_DIR}")
graphprox_warnings(graphprox_cli)
if(GRAPHPROX_WITH_TORCH)
  # The commands that run a network: export and the learned methods.
  target_sources(graphprox_cli PRIVATE export_command.cc)
  target_link_libraries(graphprox_cli PUBLIC graphprox_policy)
  target_compile_definitions(graphprox_cli PUBLIC GRAPHPROX_WITH_TORCH)
endif()

add_executable(graphprox main.cc)
target_link_libraries(graphprox PRIVATE graphprox_cli)
graphprox_warnings(graphprox)
# `graphprox bench` runs graphprox-bench, `graphprox train` the learner and
# the actors, from its own folder.
add_dependencies(graphprox graphprox-bench)
if(GRAPHPROX_WITH_TORCH)
  add_dependencies(graphprox graphprox-learner graphprox-actor)
endif()
