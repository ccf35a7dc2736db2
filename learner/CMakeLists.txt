# The learner service (graphprox-learner) arrives with the distributed-training
# issue; learner depends on common, never on actor.
add_library(graphprox_learner INTERFACE)
target_link_libraries(graphprox_learner INTERFACE graphprox_common)
