urushi_module(demo
  SOURCES demo_assets.cpp
  DEPENDS urushi::image glm::glm)
