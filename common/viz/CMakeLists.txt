graphprox_library(graphprox_viz
  SOURCES svg.cc ticks.cc curve_plot.cc
  DEPS graphprox_util)
