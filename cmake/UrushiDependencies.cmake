# Every dependency is a Debian 12 package; `tools/install-deps.sh` installs them.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(glm REQUIRED CONFIG)
find_package(hwy REQUIRED CONFIG)  # the SIMD kernels compiled per instruction set, and their dispatch
find_package(nlohmann_json 3 REQUIRED CONFIG)  # bracket sidecars, exhibit files

if(URUSHI_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(URUSHI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
