# Training on many floors: a floor as a wire message (floor_message), the
# learner's cache of floors met in chunks (floor_cache), and the actor's draw
# of a floor and robot count per episode with its density curriculum
# (episode_floors).
graphprox_library(graphprox_floors
  SOURCES floor_message.cc floor_cache.cc episode_floors.cc
  DEPS graphprox_warehouse graphprox_util graphprox_proto)
