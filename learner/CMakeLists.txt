# The learner: chunk validation, batches rebuilt from chunks, GAE, value
# normalisation (torch-free) and the PPO trainer (LibTorch, only with
# GRAPHPROX_WITH_TORCH). Depends on common, never on actor.

# The torch-free part (what fuzz/fuzz_chunk drives).
add_library(graphprox_learner_core STATIC chunk_validator.cc chunk_ingest.cc checkpoint_store.cc
                                          rollout_batch.cc gae.cc value_norm.cc)
target_include_directories(graphprox_learner_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_learner_core PUBLIC graphprox_features graphprox_transport
                                                    graphprox_util)
graphprox_warnings(graphprox_learner_core)

if(GRAPHPROX_WITH_TORCH)
  add_library(graphprox_learner STATIC ppo_trainer.cc learner_service.cc)
  target_link_libraries(graphprox_learner PUBLIC graphprox_learner_core graphprox_common
                                                 graphprox_model graphprox_policy)
  graphprox_warnings(graphprox_learner)
else()
  add_library(graphprox_learner INTERFACE)
  target_link_libraries(graphprox_learner INTERFACE graphprox_learner_core graphprox_common)
endif()

if(GRAPHPROX_WITH_TORCH)
  add_executable(graphprox-learner learner_main.cc)
  target_link_libraries(graphprox-learner PRIVATE graphprox_learner CLI11::CLI11)
  graphprox_warnings(graphprox-learner)
endif()
