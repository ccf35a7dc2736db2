# The learner: chunk validation, batches rebuilt from chunks, GAE, value
# normalisation (torch-free) and the PPO trainer (LibTorch, only with
# GRAPHPROX_WITH_TORCH). Depends on common, never on actor.
set(GRAPHPROX_LEARNER_SOURCES chunk_validator.cc chunk_ingest.cc checkpoint_store.cc rival_learners.cc
                              rollout_batch.cc gae.cc value_norm.cc actor_roster.cc receive_thread.cc
                              run_dir.cc run_end.cc)
set(GRAPHPROX_LEARNER_DEPS graphprox_common)
if(GRAPHPROX_WITH_TORCH)
  list(APPEND GRAPHPROX_LEARNER_SOURCES ppo_trainer.cc trainer_state.cc training_loop.cc
       learner_checkpoint.cc learner_service.cc learner_ranks.cc rank_exchange.cc)
  list(APPEND GRAPHPROX_LEARNER_DEPS graphprox_model graphprox_policy gloo)
  # c10d's ProcessGroupGloo and TCPStore are in Debian's libtorch_cpu, behind
  # these guards in its headers (learner_ranks.cc alone includes them).
  set_source_files_properties(learner_ranks.cc PROPERTIES COMPILE_DEFINITIONS
                              "USE_C10D_GLOO;USE_DISTRIBUTED;USE_C10D")
endif()
add_library(graphprox_learner STATIC ${GRAPHPROX_LEARNER_SOURCES})
target_include_directories(graphprox_learner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(graphprox_learner PUBLIC ${GRAPHPROX_LEARNER_DEPS})
graphprox_warnings(graphprox_learner)

if(GRAPHPROX_WITH_TORCH)
  add_executable(graphprox-learner learner_main.cc)
  target_link_libraries(graphprox-learner PRIVATE graphprox_learner CLI11::CLI11)
  graphprox_warnings(graphprox-learner)
endif()
