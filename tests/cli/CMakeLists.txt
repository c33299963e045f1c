urushi_test(cli
  SOURCES cli_test.cpp
  DEPENDS urushi::image)
target_compile_definitions(test_cli PRIVATE URUSHI_BINARY="$<TARGET_FILE:urushi>")
add_dependencies(test_cli urushi)
