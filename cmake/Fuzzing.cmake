# GRAPHPROX_FUZZ: every C++ target is built with libFuzzer's coverage
# instrumentation, AddressSanitizer and UBSan (clang only); fuzz/ adds one
# libFuzzer executable per decoder. LibTorch itself is not instrumented.
if(GRAPHPROX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GRAPHPROX_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(GRAPHPROX_SANITIZE)
    message(FATAL_ERROR "GRAPHPROX_FUZZ already sanitizes: leave GRAPHPROX_SANITIZE off")
  endif()
  # C++ only: the idlc-generated C of the envelope may be built by another compiler.
  add_compile_options(
    "$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=fuzzer-no-link,address,undefined;-fno-omit-frame-pointer;-fno-sanitize-recover=undefined;-g>")
  add_link_options(-fsanitize=address,undefined)
endif()
