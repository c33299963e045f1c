// Built instead of glfw_presenter.cpp when urushi was configured without GLFW (URUSHI_WITH_GLFW off, or
// libglfw3-dev missing): the kiosk gets one line saying so and falls back to headless output.
#include "platform/present/presenter.h"
#include "platform/present/window_testing.h"

namespace urushi {
namespace {

Error no_window() {
  return Error{
      "window: this urushi was built without GLFW (configure with libglfw3-dev installed and "
      "URUSHI_WITH_GLFW=ON); use headless output"};
}

}  // namespace

Result<std::unique_ptr<Presenter>> open_window_presenter(const WindowOptions&) {
  return no_window();
}

namespace window_testing {
Status capture_presents(Presenter&) {
  return no_window();
}
Result<ImageRgba8> last_captured_present(Presenter&) {
  return no_window();
}
Result<ImageRgba8> x11_screenshot(Presenter&) {
  return no_window();
}
Result<ImageRgba8> x11_root_screenshot(const std::string&, glm::ivec2) {
  return no_window();
}
Status request_window_size(Presenter&, glm::ivec2) {
  return no_window();
}
Status send_close_request(Presenter&) {
  return no_window();
}
Status move_x11_pointer(Presenter&, int, int) {
  return no_window();
}
Status send_x11_button(Presenter&, bool, unsigned) {
  return no_window();
}
Status send_x11_key(Presenter&, bool, unsigned long, unsigned) {
  return no_window();
}
}  // namespace window_testing

}  // namespace urushi
