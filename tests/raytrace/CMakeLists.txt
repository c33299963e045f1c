urushi_test(raytrace
  SOURCES triangle_test.cpp bvh_test.cpp camera_test.cpp tiles_test.cpp
          makie_tracer_test.cpp
  DEPENDS urushi::raytrace urushi::raster urushi::geometry urushi::brdf)
