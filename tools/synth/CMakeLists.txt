# The synthetic camera and makie item behind fixtures/makie (docs/makie.md). A tool, not part of the core:
# nothing in core/ or kiosk/ links it; the fixtures it writes are committed.
add_library(urushi_synth STATIC camera.cpp makie_item.cpp makie_fixtures.cpp)
add_library(urushi::synth ALIAS urushi_synth)
target_include_directories(urushi_synth PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_synth PUBLIC urushi::image urushi::base
                      PRIVATE nlohmann_json::nlohmann_json urushi::options)

add_executable(make_makie_fixtures make_makie_fixtures.cpp)
target_link_libraries(make_makie_fixtures PRIVATE urushi::synth urushi::options)
