urushi_module(raytrace
  SOURCES bvh.cpp camera.cpp tiles.cpp makie_tracer.cpp
  DEPENDS urushi::base urushi::geometry urushi::image urushi::brdf urushi::raster urushi::room glm::glm)
