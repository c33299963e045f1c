urushi_module(raytrace
  SOURCES bvh.cpp camera.cpp tiles.cpp makie_tracer.cpp
  DEPENDS urushi::base urushi::geometry urushi::image urushi::brdf urushi::raster glm::glm)
# The watertight triangle test needs a·b − c·d rounded as two products (triangle.h): no FMA contraction, which
# GCC does by default wherever the target has FMA (every ARM64 kiosk).
target_compile_options(urushi_raytrace PRIVATE -ffp-contract=off)
