# platform/capture: cameras for on-site capture (issue 6, docs/capture.md) behind camera.h. The V4L2 and
# libcamera backends are each built only where their headers or library are found (and can be switched off);
# the fixture source is always built.
add_library(urushi_capture STATIC)
add_library(urushi::capture ALIAS urushi_capture)
target_include_directories(urushi_capture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_capture PUBLIC urushi::base urushi::image PRIVATE urushi::options)
include(${CMAKE_CURRENT_SOURCE_DIR}/v4l2.cmake)     # the V4L2 backend and the frame conversions
include(${CMAKE_CURRENT_SOURCE_DIR}/capture.cmake)  # the registry, libcamera, the fixture source, bracketing
