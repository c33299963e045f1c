urushi_module(hdr
  SOURCES placeholder.cpp
  DEPENDS urushi::base urushi::image glm::glm)
