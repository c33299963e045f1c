urushi_module(makie
  SOURCES placeholder.cpp
  DEPENDS urushi::base urushi::image urushi::hdr glm::glm)
