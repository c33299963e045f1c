urushi_test(brdf
  SOURCES models_test.cpp merl_test.cpp table_test.cpp table_lookup_test.cpp
  DEPENDS urushi::brdf)
