// What the kiosk's one frame loop (frame_loop.h) shows: a Stage draws the frame for the visitor's pose. Two
// stages exist: the makie exhibit rasterized with its sphere maps (exhibit_stage.h) and nashiji ray traced
// progressively (nashiji_stage.h). The loop owns everything else — the presenter, the clock, input, replay and
// recording, the interaction state machine, the file watch, the error card and the log — so both stages behave
// alike towards a visitor and an operator.
//
// A StageSource makes the stage from the exhibit file (or the built-in piece without one); the loop calls it
// again whenever the file changes, and while it fails, shows the error card in a window of `broken` instead.
#pragma once

#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/interaction/settings.h"

namespace urushi::kiosk {

// The window a stage asks for (the command line's --size and --windowed take precedence).
struct StageWindow {
  glm::ivec2 frame_size{1280, 720};
  std::string title;
  bool fullscreen = true;
  bool frame_time_overlay = false;  // the frame-time line shown from the start
};

// What the loop asks a stage to draw over its picture.
struct FrameOverlay {
  const std::vector<ZoomButton>& zoom_buttons;
  bool frame_times;  // the frame-time line (toggled by the F key)
  double frame_ms;   // the previous frame's time
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual StageWindow window() const = 0;
  // The interaction's settings for this piece; the loop adds the zoom buttons for the frame's size.
  virtual InteractionSettings interaction_settings() const = 0;
  // The frame for `pose` at `size`; `image` holds the previous frame, which a progressive stage builds on.
  virtual void draw(const Pose& pose, glm::ivec2 size, const FrameOverlay& overlay, ImageRgba8& image) = 0;
  // After each frame shown in a window, at `now_s` on the loop's clock: a stage that adapts its quality to hold
  // the frame rate (exhibit_stage.h) may change it for the next frame, and says so in a line for the log.
  virtual std::string adapt(double /*now_s*/) { return {}; }
};

struct StageSource {
  std::function<Result<std::unique_ptr<Stage>>()> load;
  StageWindow broken;  // the window while the file cannot be shown
  // Without a display (headless by fallback), a file broken from the start writes error-card frames (true) or
  // ends the run with its one line (false). With --headless asked for, it always ends the run.
  bool card_without_display = false;
};

}  // namespace urushi::kiosk
