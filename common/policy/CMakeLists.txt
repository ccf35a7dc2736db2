# Running and exporting a policy (LibTorch): the learned methods of eval and
# plan, and the export that `graphprox export` and the learner share. Only
# built with GRAPHPROX_WITH_TORCH.
graphprox_library(graphprox_policy
  SOURCES export_policy.cc learned_controller.cc learned_methods.cc policy_preferences.cc
  DEPS graphprox_eval graphprox_config graphprox_model)
