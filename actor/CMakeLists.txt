# The actor: a rollout worker over a shard of simulators with batched LibTorch
# inference. Depends on common, never on learner. Without LibTorch only the
# interface target remains.
if(GRAPHPROX_WITH_TORCH)
  add_library(graphprox_actor STATIC rollout_worker.cc actor_service.cc)
  target_include_directories(graphprox_actor PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(graphprox_actor PUBLIC graphprox_common graphprox_model)
  graphprox_warnings(graphprox_actor)
  add_executable(graphprox-actor actor_main.cc)
  target_link_libraries(graphprox-actor PRIVATE graphprox_actor CLI11::CLI11)
  graphprox_warnings(graphprox-actor)
else()
  add_library(graphprox_actor INTERFACE)
  target_link_libraries(graphprox_actor INTERFACE graphprox_common)
endif()
