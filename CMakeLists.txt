cmake_minimum_required(VERSION 3.25)
project(urushi VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Software-only renderer of Japanese lacquer ware for GPU-less museum kiosks")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(URUSHI_BUILD_TESTS "Build the unit tests" ON)
option(URUSHI_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(URUSHI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# Mesa's llvmpipe (through OSMesa) as the reference for conformance and speed; never a runtime dependency.
option(URUSHI_WITH_LLVMPIPE "Build the llvmpipe comparison tools (needs libosmesa6-dev)" OFF)
# The libFuzzer targets of tests/fuzz and the core modules they read with, nothing else (the `fuzz` preset, clang).
option(URUSHI_BUILD_FUZZERS "Build only the fuzz targets (needs clang and libFuzzer)" OFF)

include(cmake/UrushiWarnings.cmake)
include(cmake/UrushiDependencies.cmake)

if(URUSHI_BUILD_FUZZERS)
  # Every object instrumented for libFuzzer's coverage and checked by ASan and UBSan (a UB report ends the run, so
  # the input is kept); only the fuzz targets link libFuzzer itself (tests/fuzz).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fsanitize=fuzzer-no-link
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_subdirectory(core)
if(URUSHI_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(platform)
add_subdirectory(kiosk)
add_subdirectory(tools/synth)  # the synthetic camera and makie item behind fixtures/makie

if(URUSHI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(URUSHI_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(tools/llvmpipe)  # the OSMesa parts only with URUSHI_WITH_LLVMPIPE
add_subdirectory(tools/nashiji)   # nashiji_measure: the depth and platelet tables of docs/nashiji.md
