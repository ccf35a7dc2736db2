configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/util/version.h @ONLY)
graphprox_library(graphprox_util
  SOURCES atomic_file.cc child_process.cc closest_name.cc input_error.cc json_reader.cc json_writer.cc logging.cc
          machine.cc process_memory.cc command_main.cc free_port.cc
          proto_json.cc
  DEPS spdlog::spdlog fmt::fmt protobuf::libprotobuf CLI11::CLI11)
target_include_directories(graphprox_util PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
