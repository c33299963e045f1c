# Placeholder: the registry, libcamera, the fixture source and bracketing (target_sources(urushi_capture ...)).
target_sources(urushi_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/capture_placeholder.cpp)
