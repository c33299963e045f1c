// The kiosk program's own numbers, in one place with their defaults: what an installer or a curator may want to
// change that is not a property of one exhibit (an exhibit file sets the piece's limits, timings and look;
// core/interaction/settings.h holds the interaction's defaults). `urushi fidelity` reads the sphere-map size
// from here so that it measures the kiosk as the kiosk runs.
//
// Conventions: sizes in pixels, times in seconds unless the name says otherwise, distances in metres.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/interaction/settings.h"

namespace urushi {

// The two on-screen zoom buttons (for touch panels that cannot pinch), stacked at the frame's right edge,
// centred vertically: "+" above "−".
struct ZoomButtonLayout {
  int min_side = 24;               // a fingertip, on the smallest frames
  int frame_height_per_side = 12;  // otherwise a side is the frame's height divided by this
  float side_per_gap = 3.0f;       // the gap to the edge and between the buttons is a side divided by this
};

// Where the visitor may move the nashiji piece (pitch in degrees, distance in metres): the built-in lid is seen
// from above only, a curved piece from the side too.
struct NashijiLimits {
  double lid_min_pitch = 15, lid_max_pitch = 85;
  double lid_min_distance = 0.08, lid_max_distance = 0.5;
  double curved_min_pitch = -10, curved_max_pitch = 85;
  double curved_min_distance = 0.4, curved_max_distance = 2.5;  // times the piece's home distance
};

struct KioskSettings {
  int sphere_map_size = 256;  // the metal's and the coat's sphere maps (paper §3.2), square
  ZoomButtonLayout zoom_buttons;

  // Nashiji (--nashiji): the frame without an exhibit file, the samples per pixel once refined, the limits.
  glm::ivec2 nashiji_frame_size{1280, 720};
  int nashiji_refined_samples = 16;
  NashijiLimits nashiji_limits;

  int headless_frames = 300;     // a headless run without --frames
  double reload_check_s = 1.0;   // a changed exhibit file is read again within this
  double log_interval_s = 1.0;   // a failure repeating every frame is logged at most once per this
  int error_card_pause_ms = 50;  // in a window, the error card is redrawn this often (a card, not an animation)

  // --benchmark: frames timed after a warm-up, the turntable's turn per frame (the attract speed at 60 frames a
  // second) and, in the second run, the light gesture's swing.
  int benchmark_frames = 300, benchmark_warmup = 10;
  double benchmark_turn_deg_s = 5.6, benchmark_fps = 60.0;
  double benchmark_light_swing_deg = 30.0, benchmark_light_rad_per_frame = 0.05;

  // --soak: the frame size, the kiosk time per frame (a 90 s idle timeout is 900 frames), the pause before the
  // recorded visitor comes back, and the frame after which the resident memory is the baseline.
  glm::ivec2 soak_frame_size{320, 180};
  double soak_step_s = 0.1;
  double soak_visitor_pause_s = 5.0;
  int soak_baseline_frame = 100;
};

// The zoom buttons of `layout` on a frame of `size`.
std::vector<ZoomButton> zoom_buttons(glm::ivec2 size, const ZoomButtonLayout& layout);

}  // namespace urushi
