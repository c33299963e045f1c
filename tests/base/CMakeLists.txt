urushi_test(base
  SOURCES base_test.cpp
  DEPENDS urushi::base)
