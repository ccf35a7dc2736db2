# The `graphprox` command line: subcommands in a library, main on top.
add_library(graphprox_cli STATIC eval_command.cc plan_command.cc bench_command.cc
                               bench_planners.cc setup_flags.cc)
target_include_directories(graphprox_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_cli PUBLIC graphprox_common CLI11::CLI11)
graphprox_warnings(graphprox_cli)
if(GRAPHPROX_WITH_TORCH)
  # `graphprox bench model`; the only CLI file that includes LibTorch.
  target_sources(graphprox_cli PRIVATE bench_model.cc)
  target_link_libraries(graphprox_cli PUBLIC graphprox_model ${CMAKE_DL_LIBS})
  target_compile_definitions(graphprox_cli PRIVATE GRAPHPROX_WITH_TORCH
                                                   GRAPHPROX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_executable(graphprox main.cc)
target_link_libraries(graphprox PRIVATE graphprox_cli)
graphprox_warnings(graphprox)
