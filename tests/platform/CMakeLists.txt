# The presenters: headless PNG frames always; the GLFW window under a private Xvfb when it is built in (the tests
# skip with a message when the Xvfb binary is missing; tools/install-deps.sh installs xvfb).
urushi_test(platform
  SOURCES headless_test.cpp
  DEPENDS urushi::platform)
# Under the asan preset, Mesa's software GL leaks 112 bytes per process behind GLFW (two callocs made inside the
# driver, which LeakSanitizer cannot trace back through Mesa's frames to suppress them by library): the window
# tests run with leak detection off, all other checks on. The ASAN variables mean nothing to other builds.
urushi_test(window
  SOURCES window_test.cpp xvfb.cpp
  DEPENDS urushi::platform ZLIB::ZLIB
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
# One window test runs the kiosk itself: a broken exhibit keeps its error card up until the file is fixed.
target_compile_definitions(test_window PRIVATE URUSHI_KIOSK_BINARY="${URUSHI_RUN}$<TARGET_FILE:urushi-kiosk>"
                                               URUSHI_EXHIBITS="${PROJECT_SOURCE_DIR}/exhibits")
add_dependencies(test_window urushi-kiosk)
