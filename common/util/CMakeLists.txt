configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/util/version.h @ONLY)
graphprox_library(graphprox_util
  SOURCES atomic_file.cc child_process.cc input_error.cc json_writer.cc logging.cc
  DEPS spdlog::spdlog fmt::fmt)
target_include_directories(graphprox_util PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
