urushi_module(spheremap
  SOURCES fast_spheremap.cpp reference.cpp sphere_map.cpp
  DEPENDS urushi::base urushi::image urushi::raster urushi::brdf glm::glm)
