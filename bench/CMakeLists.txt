# The benchmarks (`graphprox bench`): a library on top of cli/ (its command
# line frame) and the services it measures, and graphprox-bench, which
# `graphprox bench` runs from beside itself. Nothing in cli/ depends on it.
add_library(graphprox_bench STATIC bench_command.cc bench_sim.cc bench_planners.cc bench_transport.cc)
target_include_directories(graphprox_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_bench PUBLIC graphprox_cli graphprox_common CLI11::CLI11)
graphprox_warnings(graphprox_bench)
if(GRAPHPROX_WITH_TORCH)
  # bench model, learner, flood and soak run the network, the rollout and the
  # learner's PPO and receive path in-process.
  target_sources(graphprox_bench PRIVATE bench_model.cc bench_learner.cc bench_lifelong.cc op_profile.cc bench_service.cc
                                         chunk_publisher.cc synthetic_actors.cc status_log.cc)
  target_link_libraries(graphprox_bench PUBLIC graphprox_actor graphprox_learner)
  target_compile_definitions(graphprox_bench PRIVATE GRAPHPROX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

add_executable(graphprox-bench main.cc)
target_link_libraries(graphprox-bench PRIVATE graphprox_bench)
graphprox_warnings(graphprox-bench)
if(GRAPHPROX_WITH_TORCH)
  # bench flood and soak start these from beside graphprox-bench (and bench
  # learner `graphprox train`, which depends on graphprox-bench).
  add_dependencies(graphprox-bench graphprox-learner graphprox-actor)
endif()
