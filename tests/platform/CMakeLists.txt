# The presenters: headless PNG frames always; the GLFW window under a private Xvfb when it is built in (the tests
# skip with a message when the Xvfb binary is missing; tools/install-deps.sh installs xvfb).
urushi_test(platform
  SOURCES headless_test.cpp window_test.cpp xvfb.cpp
  DEPENDS urushi::platform)
