# The fixture source, bracketing, libcamera (as far as no camera allows) and `urushi capture`.
urushi_test(capture
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fixture_camera_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bracket_test.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/libcamera_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli_capture_test.cpp
  DEPENDS urushi::capture urushi::hdr urushi::image)
target_compile_definitions(test_capture PRIVATE URUSHI_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi>")
add_dependencies(test_capture urushi)
# The libcamera backend's control, metadata and frame code, on libcamera's own types without a camera.
if(URUSHI_WITH_LIBCAMERA)
  target_sources(test_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/libcamera_controls_test.cpp)
  target_link_libraries(test_capture PRIVATE PkgConfig::LIBCAMERA)
endif()
