urushi_test(interaction
  SOURCES interaction_test.cpp
  DEPENDS urushi::interaction)

# Regenerates fixtures/interaction/visitor.txt; see fixtures/interaction/README.md.
add_executable(make_interaction_fixtures EXCLUDE_FROM_ALL make_fixtures.cpp)
target_link_libraries(make_interaction_fixtures PRIVATE urushi::interaction urushi::options)
