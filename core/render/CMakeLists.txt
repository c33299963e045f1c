urushi_module(render
  SOURCES exhibit_renderer.cpp tone_map.cpp
  DEPENDS urushi::base urushi::image urushi::geometry urushi::raster urushi::brdf urushi::spheremap glm::glm)
