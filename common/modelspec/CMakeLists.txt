# Which model a run uses and its settings, without LibTorch: the config loader
# (built even with GRAPHPROX_WITH_TORCH=OFF) and common/model both use it.
graphprox_library(graphprox_modelspec
  SOURCES graphprox_config.cc mappo_cnn_config.cc model_spec.cc model_proto.cc
  DEPS graphprox_features graphprox_proto)
