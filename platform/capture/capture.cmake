# The registry, the fixture source, bracketing and the libcamera backend (docs/capture.md).
target_sources(urushi_capture PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/camera.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fixture_camera.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bracketing.cpp)
# The fixture source reads core/hdr's bracket sidecar; the bracketing writes it.
target_link_libraries(urushi_capture PUBLIC urushi::hdr PRIVATE nlohmann_json::nlohmann_json)

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LIBCAMERA QUIET IMPORTED_TARGET GLOBAL libcamera)  # GLOBAL: the tests use it too
endif()
option(URUSHI_WITH_LIBCAMERA "Build the libcamera capture backend" ${LIBCAMERA_FOUND})
if(URUSHI_WITH_LIBCAMERA AND NOT LIBCAMERA_FOUND)
  message(FATAL_ERROR "URUSHI_WITH_LIBCAMERA is ON but libcamera was not found (install libcamera-dev)")
endif()
if(URUSHI_WITH_LIBCAMERA)
  message(STATUS "urushi: libcamera ${LIBCAMERA_VERSION} capture backend")
  target_sources(urushi_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/libcamera_camera.cpp
                                        ${CMAKE_CURRENT_SOURCE_DIR}/libcamera_controls.cpp)
  target_link_libraries(urushi_capture PRIVATE PkgConfig::LIBCAMERA)
else()
  target_sources(urushi_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/libcamera_stub.cpp)
endif()
