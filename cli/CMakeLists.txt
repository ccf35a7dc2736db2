# The `graphprox` command line: subcommands in a library, main on top.
add_library(graphprox_cli STATIC eval_command.cc plan_command.cc bench_command.cc learned_methods.cc
                               bench_planners.cc setup_flags.cc)
target_include_directories(graphprox_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_cli PUBLIC graphprox_common CLI11::CLI11)
if(GRAPHPROX_WITH_TORCH)
  target_sources(graphprox_cli PRIVATE export_command.cc)
  target_link_libraries(graphprox_cli PUBLIC graphprox_policy)
  target_compile_definitions(graphprox_cli PUBLIC GRAPHPROX_WITH_TORCH)
endif()
graphprox_warnings(graphprox_cli)

add_executable(graphprox main.cc)
target_link_libraries(graphprox PRIVATE graphprox_cli)
graphprox_warnings(graphprox)
