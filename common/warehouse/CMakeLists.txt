graphprox_library(graphprox_warehouse
  SOURCES grid_map.cc bfs.cc text_input.cc movingai.cc warehouse_generator.cc tasks.cc
    floor_families.cc lifelong_tasks.cc
  DEPS graphprox_util)
