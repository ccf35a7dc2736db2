# The LibTorch models. Only built with GRAPHPROX_WITH_TORCH. LibTorch headers
# compile slowly (~30 s per file): keep the files that include them few. Their
# torch-free settings live in common/modelspec.
graphprox_library(graphprox_model
  SOURCES graphprox_net.cc graph_ops.cc intent_windows.cc local_rows.cc mappo_cnn.cc model_registry.cc policy_weights.cc policy_file.cc
          policy_source.cc checkpoint_file.cc torch_archive.cc pickle_scan.cc plain_policy.cc torch_runtime.cc
  DEPS graphprox_modelspec graphprox_features graphprox_proto graphprox_util ${TORCH_LIBRARIES}
       ${CMAKE_DL_LIBS})
target_include_directories(graphprox_model SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
