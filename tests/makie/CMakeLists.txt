urushi_test(makie
  SOURCES makie_test.cpp makie_cli_test.cpp
  DEPENDS urushi::makie)
target_compile_definitions(test_makie PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_makie urushi)

# Regenerates fixtures/decompose (see its README); not part of the test run.
add_executable(make_decompose_fixtures make_fixtures.cpp)
target_link_libraries(make_decompose_fixtures PRIVATE urushi::makie urushi::options)
