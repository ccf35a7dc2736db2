#Running an exported policy(LibTorch) : the learned methods of eval, plan and
#render.Only built with GRAPHPROX_WITH_TORCH.
graphprox_library(
    graphprox_policy SOURCES learned_controller.cc DEPS graphprox_eval graphprox_model)
