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

include(cmake/UrushiWarnings.cmake)
include(cmake/UrushiDependencies.cmake)

add_subdirectory(core)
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
