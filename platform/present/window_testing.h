// Test-only hooks into a presenter made by open_window_presenter: they let tests/platform check, under Xvfb, what
// the window really shows and drive it as a window manager would. Every hook fails with one line for any other
// presenter, or when the window presenter (or Xlib, for the X11 hooks) was not built in. The kiosk never calls
// these.
#pragma once

#include <glm/glm.hpp>
#include <string>

#include "core/base/result.h"
#include "core/image/image.h"
#include "platform/present/presenter.h"

namespace urushi::window_testing {

// What the last present() drew, read with glReadPixels from the back buffer just before it was swapped (the
// front buffer of a software GL's window cannot be read back reliably); row 0 at the top. Empty until a
// present() after capture_presents(window) has run.
Status capture_presents(Presenter& window);
Result<ImageRgba8> last_captured_present(Presenter& window);

// The window's pixels as the X server holds them (XGetImage): a screenshot independent of GL.
Result<ImageRgba8> x11_screenshot(Presenter& window);
// The top-left `size` pixels of the screen of X display `display_name` (":99"), windows of other processes
// included: what a visitor sees of a kiosk that a test started as a program.
Result<ImageRgba8> x11_root_screenshot(const std::string& display_name, glm::ivec2 size);

// Asks for a new window size (glfwSetWindowSize); the resulting kResize arrives through poll().
Status request_window_size(Presenter& window, glm::ivec2 size);

// Sends WM_DELETE_WINDOW, as a window manager's close button does; kClose arrives through poll().
Status send_close_request(Presenter& window);

// X11 input on the window, as the server delivers it: the pointer moved to window pixel (x, y) (XWarpPointer,
// a real motion), a button pressed or released (XSendEvent; X button numbers: 1 left, 3 right, 4/5 the wheel),
// a key pressed or released by X keysym with an X modifier state (ShiftMask = 1, ControlMask = 4).
Status move_x11_pointer(Presenter& window, int x, int y);
Status send_x11_button(Presenter& window, bool press, unsigned button);
Status send_x11_key(Presenter& window, bool press, unsigned long keysym, unsigned state);

}  // namespace urushi::window_testing
