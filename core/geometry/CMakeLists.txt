urushi_module(geometry
  SOURCES mesh.cpp obj.cpp polygon.cpp profile.cpp shapes.cpp flat_region.cpp
  DEPENDS urushi::base glm::glm)
