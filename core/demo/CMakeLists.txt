urushi_module(demo
  SOURCES demo_assets.cpp
  DEPENDS urushi::base urushi::image urushi::makie glm::glm)
