# The LibTorch models. Only built with GRAPHPROX_WITH_TORCH. LibTorch headers
# compile slowly (~30 s per file): keep the files that include them few.
graphprox_library(graphprox_model
  SOURCES model_config.cc graphprox_net.cc policy_weights.cc policy_file.cc torch_runtime.cc
  DEPS graphprox_features graphprox_proto ${TORCH_LIBRARIES})
target_include_directories(graphprox_model SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
