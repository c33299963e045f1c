# The llvmpipe comparison: urushi's rasterizer against Mesa's llvmpipe (through OSMesa), picture by picture
# (urushi-conformance) and frame time by frame time (urushi-bench-llvmpipe). Mesa is a development and benchmark
# reference only, so the OSMesa targets exist only when URUSHI_WITH_LLVMPIPE is ON and nothing else links them.
# The scenes library does not touch OSMesa and is always built: the golden-image tests render the very same
# scenes without Mesa.
add_library(urushi_llvmpipe_scenes STATIC scenes.cpp shadow_scenes.cpp stencil_scenes.cpp)
add_library(urushi::llvmpipe_scenes ALIAS urushi_llvmpipe_scenes)
target_include_directories(urushi_llvmpipe_scenes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_llvmpipe_scenes PUBLIC urushi::raster urushi::demo urushi::render PRIVATE urushi::options)

if(NOT URUSHI_WITH_LLVMPIPE)
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# libOSMesa exports the GL entry points itself; linking GLVND's libGL as well would route them elsewhere.
add_library(urushi_gl_reference STATIC gl_reference.cpp)
add_library(urushi::gl_reference ALIAS urushi_gl_reference)
target_include_directories(urushi_gl_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_gl_reference PUBLIC urushi::core PRIVATE PkgConfig::OSMESA urushi::options)

add_executable(urushi-conformance conformance.cpp conformance_report.cpp)
target_link_libraries(urushi-conformance PRIVATE urushi::llvmpipe_scenes urushi::gl_reference urushi::common
                      urushi::options)

add_executable(urushi-bench-llvmpipe bench_llvmpipe.cpp llvmpipe_worker.cpp)
target_link_libraries(urushi-bench-llvmpipe PRIVATE urushi::gl_reference urushi::render urushi::common urushi::options)
