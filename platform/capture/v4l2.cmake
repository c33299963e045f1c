# Placeholder: the V4L2 backend and conversions (target_sources(urushi_capture ...)).
target_sources(urushi_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_placeholder.cpp)
