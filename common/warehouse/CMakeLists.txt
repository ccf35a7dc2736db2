graphprox_library(graphprox_warehouse
  SOURCES grid_map.cc bfs.cc movingai.cc warehouse_generator.cc tasks.cc floor_families.cc
  DEPS graphprox_util)
