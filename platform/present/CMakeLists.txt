# urushi::platform — showing the kiosk's frames (presenter.h). The headless presenter (PNG frames) is always built;
# the GLFW window only with URUSHI_WITH_GLFW and when GLFW and OpenGL are found. Nothing in core/ links this.
option(URUSHI_WITH_GLFW "Build the GLFW window presenter (needs libglfw3-dev)" ON)

set(urushi_window_sources no_window_presenter.cpp)
set(urushi_window OFF)  # a local: installing GLFW later and re-running cmake brings the window back
if(URUSHI_WITH_GLFW)
  find_package(glfw3 3.3 CONFIG QUIET)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL QUIET)
  # The test hooks (screenshot from the X server, a window manager's close request) need Xlib.
  find_package(X11 QUIET)
  if(NOT glfw3_FOUND)
    message(STATUS "urushi: GLFW not found (install libglfw3-dev): no window presenter, headless output only")
  elseif(NOT OPENGL_FOUND)
    message(STATUS "urushi: OpenGL not found (install libgl-dev): no window presenter, headless output only")
  else()
    set(urushi_window ON)
    set(urushi_window_sources glfw_presenter.cpp glfw_input.cpp)
  endif()
else()
  message(STATUS "urushi: URUSHI_WITH_GLFW is OFF: no window presenter, headless output only")
endif()

add_library(urushi_platform STATIC headless_presenter.cpp ${urushi_window_sources})
add_library(urushi::platform ALIAS urushi_platform)
target_include_directories(urushi_platform PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(urushi_platform PUBLIC urushi::base urushi::image glm::glm PRIVATE urushi::options)
if(urushi_window)
  target_link_libraries(urushi_platform PRIVATE glfw OpenGL::GL)
  # PUBLIC so that tests/platform knows whether to open a window.
  target_compile_definitions(urushi_platform PUBLIC URUSHI_HAVE_GLFW=1)
  if(X11_FOUND)
    target_link_libraries(urushi_platform PRIVATE X11::X11)
    target_compile_definitions(urushi_platform PRIVATE URUSHI_HAVE_X11=1)
  endif()
endif()
