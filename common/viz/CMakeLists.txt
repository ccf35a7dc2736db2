graphprox_library(graphprox_viz
  SOURCES svg.cc
  DEPS graphprox_util)
