urushi_test(demo
  SOURCES demo_test.cpp
  DEPENDS urushi::demo)
