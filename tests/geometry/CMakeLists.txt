urushi_test(geometry
  SOURCES mesh_test.cpp polygon_test.cpp obj_test.cpp shapes_test.cpp
  DEPENDS urushi::geometry)
