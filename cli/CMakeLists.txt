# The `graphprox` command line: subcommands in a library, main on top.
add_library(graphprox_cli STATIC eval_command.cc plan_command.cc bench_command.cc
                               bench_planners.cc bench_transport.cc setup_flags.cc)
target_include_directories(graphprox_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_cli PUBLIC graphprox_common CLI11::CLI11)
graphprox_warnings(graphprox_cli)

add_executable(graphprox main.cc)
target_link_libraries(graphprox PRIVATE graphprox_cli)
graphprox_warnings(graphprox)
