# The capture tests: the V4L2 backend against an emulated device, and the fixture source, bracketing, libcamera
# (as far as no camera allows) and `urushi capture`.
include(${CMAKE_CURRENT_SOURCE_DIR}/v4l2_tests.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/capture_tests.cmake)
