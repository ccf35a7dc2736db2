cmake_minimum_required(VERSION 3.25)
project(graphprox VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRAPHPROX_WERROR "Treat compiler warnings as errors" OFF)
option(GRAPHPROX_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GRAPHPROX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GRAPHPROX_WITH_TORCH "Build the LibTorch models (common/model) and their tests" ON)
option(GRAPHPROX_FUZZ "Build the libFuzzer targets in fuzz/ (clang; see fuzz/README.md)" OFF)
set(GRAPHPROX_DATA_DIR "${CMAKE_SOURCE_DIR}/data/mapf-benchmark"
    CACHE PATH "MovingAI benchmark files used by tests and examples")
set(GRAPHPROX_POLICY_DIR "${CMAKE_SOURCE_DIR}/policies"
    CACHE PATH "Committed policies: a learned method without --policy runs <dir>/<kind>/policy.pt")

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(cmake/Warnings.cmake)
include(cmake/Fuzzing.cmake)

find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(CycloneDDS REQUIRED)  # also brings idlc_generate (proto/)

add_subdirectory(proto)
add_subdirectory(common)
if(GRAPHPROX_WITH_TORCH)
  # Torch adds -D_GLIBCXX_USE_CXX11_ABI=1 through its imported target; its
  # headers are included as SYSTEM (common/model) so -Werror applies to ours only.
  find_package(Torch REQUIRED)
  find_package(Gloo REQUIRED)  # learner ranks (c10d ProcessGroupGloo); libgloo-dev
  add_subdirectory(common/model)
  add_subdirectory(common/policy)
endif()
add_subdirectory(actor)
add_subdirectory(learner)
add_subdirectory(cli)
add_subdirectory(bench)
if(GRAPHPROX_FUZZ)
  add_subdirectory(fuzz)
endif()

if(GRAPHPROX_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
