// Showing the kiosk's frames (platform/present): one small interface for a window and for headless output.
// The frame is always rendered by urushi on the CPU; a presenter only shows it (a window, through whatever GL the
// machine has, Mesa's software GL on a machine without a GPU) or writes it (PNG frames), and reports the
// visitor's input.
#pragma once

#include <filesystem>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/interaction/input.h"

namespace urushi {

class Presenter {
 public:
  virtual ~Presenter() = default;
  // The size frames should have now (a window's framebuffer follows resizes; headless output keeps its size).
  virtual glm::ivec2 size() const = 0;
  // Shows or writes one frame of size(); an error is one line, and the presenter stays usable.
  virtual Status present(const ImageRgba8& frame) = 0;
  // The input events since the last call, in order, stamped with `now` (the caller's clock).
  virtual std::vector<InputEvent> poll(double now) = 0;
};

struct WindowOptions {
  std::string title = "urushi";
  glm::ivec2 size{1280, 720};
  bool fullscreen = false;
  bool hide_cursor = true;  // a kiosk shows no cursor
};

// A window (GLFW). Fails with one line when GLFW was not built in, or there is no display (DISPLAY/WAYLAND_DISPLAY
// unset or unreachable), so the kiosk can say so and fall back to headless output.
Result<std::unique_ptr<Presenter>> open_window_presenter(const WindowOptions& options);

// Writes each presented frame as DIR/frame_NNNNNN.png (atomically); reports no input.
Result<std::unique_ptr<Presenter>> open_headless_presenter(const std::filesystem::path& folder, glm::ivec2 size);

}  // namespace urushi
