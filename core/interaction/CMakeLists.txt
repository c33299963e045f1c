urushi_module(interaction
  SOURCES placeholder.cpp
  DEPENDS urushi::base glm::glm)
