add_executable(bench_raster bench_raster.cpp)
target_link_libraries(bench_raster PRIVATE urushi::render urushi::options benchmark::benchmark)

add_executable(bench_obj bench_obj.cpp)
target_link_libraries(bench_obj PRIVATE urushi::geometry urushi::options benchmark::benchmark)

add_executable(bench_spheremap bench_spheremap.cpp)
target_link_libraries(bench_spheremap PRIVATE urushi::core urushi::options benchmark::benchmark)

add_executable(bench_hdr bench_hdr.cpp)
target_link_libraries(bench_hdr PRIVATE urushi::core urushi::synth urushi::options benchmark::benchmark)

add_executable(bench_makie bench_makie.cpp)
target_link_libraries(bench_makie PRIVATE urushi::core urushi::options benchmark::benchmark)

add_executable(bench_capture bench_capture.cpp)
target_link_libraries(bench_capture PRIVATE urushi::capture urushi::options benchmark::benchmark)

# The ray tracer's benchmark; Embree 3 (libembree-dev, amd64 only) is the optional comparison.
add_executable(bench_raytrace bench_raytrace.cpp)
target_link_libraries(bench_raytrace PRIVATE urushi::raytrace urushi::exhibit urushi::render urushi::options
                      benchmark::benchmark)
find_package(embree 3 QUIET)
if(embree_FOUND)
  target_link_libraries(bench_raytrace PRIVATE embree)
  target_compile_definitions(bench_raytrace PRIVATE URUSHI_HAVE_EMBREE)
endif()

# The ray–flake tests of nashiji (exact superellipsoid and platelet).
add_executable(bench_nashiji bench_nashiji.cpp)
target_link_libraries(bench_nashiji PRIVATE urushi::nashiji urushi::options benchmark::benchmark)

# Issue 8's speed measurement: the nashiji tracer and its flake index against Embree 3's oriented discs on the
# same flakes and the same refracted rays (Embree optional, as for bench_raytrace).
add_executable(bench_nashiji_trace bench_nashiji_trace.cpp)
target_link_libraries(bench_nashiji_trace PRIVATE urushi::nashiji urushi::options benchmark::benchmark)
if(embree_FOUND)
  target_link_libraries(bench_nashiji_trace PRIVATE embree)
  target_compile_definitions(bench_nashiji_trace PRIVATE URUSHI_HAVE_EMBREE)
endif()

# Issue 21's room light: the room's share of the sphere maps per count of lights, and the coat's transmittance
# per vertex.
add_executable(bench_room bench_room.cpp)
target_link_libraries(bench_room PRIVATE urushi::render urushi::exhibit urushi::options benchmark::benchmark)
