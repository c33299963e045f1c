urushi_test(exhibit
  SOURCES exhibit_test.cpp quality_test.cpp
  DEPENDS urushi::exhibit urushi::image)
target_compile_definitions(test_exhibit PRIVATE URUSHI_EXHIBITS="${PROJECT_SOURCE_DIR}/exhibits")
