# The V4L2 backend and the frame conversions (issue 6). The conversions (YUYV, NV12, MJPEG → RGBA8) are always
# built; the backend only with URUSHI_WITH_V4L2, on by default where <linux/videodev2.h> is found. Off, a stub
# lists no camera and refuses to open one with a one-line "not built" error.
include(CheckIncludeFileCXX)
check_include_file_cxx(linux/videodev2.h URUSHI_HAVE_VIDEODEV2)
option(URUSHI_WITH_V4L2 "Build the V4L2 capture backend (needs linux/videodev2.h)" ${URUSHI_HAVE_VIDEODEV2})
if(URUSHI_WITH_V4L2 AND NOT URUSHI_HAVE_VIDEODEV2)
  message(FATAL_ERROR "URUSHI_WITH_V4L2 is ON but linux/videodev2.h was not found")
endif()

target_sources(urushi_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/convert.cpp)
target_link_libraries(urushi_capture PRIVATE JPEG::JPEG)
# The YUV loops are written for the vectoriser; -O2 of g++ 12 only tries the cheapest loops. Portable SSE2/NEON.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/convert.cpp PROPERTIES COMPILE_OPTIONS "-O3")
endif()

if(URUSHI_WITH_V4L2)
  target_sources(urushi_capture PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_camera.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_kernel_io.cpp)
else()
  target_sources(urushi_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/v4l2_off.cpp)
endif()
