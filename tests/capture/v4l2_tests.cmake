# The V4L2 backend against the in-process emulated device, and the frame conversions (issue 6).
if(URUSHI_WITH_V4L2)
  urushi_test(capture_v4l2
    SOURCES
      ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_convert_test.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_camera_test.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/emulated_v4l2.cpp
    DEPENDS urushi::capture urushi::image)
else()
  urushi_test(capture_v4l2
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_convert_test.cpp
    DEPENDS urushi::capture urushi::image)
endif()
