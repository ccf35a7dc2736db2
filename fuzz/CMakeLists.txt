# One libFuzzer executable per decoder of wire and file input (fuzz/README.md).
# Only with GRAPHPROX_FUZZ, which instruments every target (cmake/Fuzzing.cmake).
add_custom_target(graphprox_fuzzers)

function(graphprox_fuzzer name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  graphprox_warnings(${name})
  add_dependencies(graphprox_fuzzers ${name})
endfunction()

graphprox_fuzzer(fuzz_envelope DEPS graphprox_transport graphprox_modelspec)
graphprox_fuzzer(fuzz_chunk DEPS graphprox_learner graphprox_modelspec)
graphprox_fuzzer(fuzz_config DEPS graphprox_config)
target_compile_definitions(fuzz_config
                           PRIVATE GRAPHPROX_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
graphprox_fuzzer(fuzz_map DEPS graphprox_warehouse)
graphprox_fuzzer(fuzz_scen DEPS graphprox_warehouse)
target_compile_definitions(fuzz_scen
                           PRIVATE GRAPHPROX_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")
if(GRAPHPROX_WITH_TORCH)
  graphprox_fuzzer(fuzz_weights DEPS graphprox_model)
  graphprox_fuzzer(fuzz_policy_file DEPS graphprox_model)
  # Not a fuzzer: writes the seeds of serialised messages (fuzz/README.md).
  add_executable(write_seeds write_seeds.cc)
  target_include_directories(write_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(write_seeds PRIVATE graphprox_model graphprox_features)
  graphprox_warnings(write_seeds)
endif()
