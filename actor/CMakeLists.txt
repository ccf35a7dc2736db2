# The actor service (graphprox-actor) arrives with the distributed-training
# issue; the target exists now so the dependency rule is fixed from the start:
# actor depends on common, never on learner.
add_library(graphprox_actor INTERFACE)
target_link_libraries(graphprox_actor INTERFACE graphprox_common)
