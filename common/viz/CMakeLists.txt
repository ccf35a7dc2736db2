graphprox_library(graphprox_viz
  SOURCES svg.cc legend.cc map_svg.cc episode_svg.cc ticks.cc curve_plot.cc
  DEPS graphprox_sim graphprox_util)
