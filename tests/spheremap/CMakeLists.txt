urushi_test(spheremap
  SOURCES spheremap_test.cpp
  DEPENDS urushi::spheremap)
