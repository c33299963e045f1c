// The pose of the exhibit (how the visitor sees the piece and where its movable light is) and every setting
// of the attract/interaction behaviour. The kiosk maps the exhibit file's values onto InteractionSettings;
// the defaults below are the ones a curator gets without saying anything, gathered here as the one place to
// read them (core/exhibit documents the keys that set them).
//
// Conventions: angles in degrees, times in seconds, distances in the scene's units, window positions in
// pixels with y down (as InputEvent gives them).
// clang-format off
//   yaw          the piece's turn about the vertical axis; positive turns its front to the viewer's right
//                (dragging right increases it). A turntable's yaw is kept in [-180, 180).
//   pitch        the camera's elevation above the horizontal; dragging down increases it (more of the top
//                shows).
//   distance     the camera's distance from the orbit centre; zooming in decreases it.
//   light_yaw,   the movable light's offset from its home direction, about the vertical axis and in
//   light_pitch  elevation (up the screen raises it); moving it lets the visitor see the makie gold's
//                flip-flop as the paper's renderer recomputes its sphere maps (§3.3).
// clang-format on
#pragma once

#include <vector>

#include "core/base/result.h"
#include "core/interaction/input.h"

namespace urushi {

struct Pose {
  double yaw = 0, pitch = 15, distance = 3;
  double light_yaw = 0, light_pitch = 0;
  bool operator==(const Pose&) const = default;
};

struct PoseLimits {
  bool yaw_limited = false;  // false: a turntable, yaw wraps around
  double min_yaw = -180, max_yaw = 180;
  double min_pitch = -10, max_pitch = 60;
  double min_distance = 1.5, max_distance = 6;
  double max_light_yaw = 90;  // |light_yaw| <= this
  double min_light_pitch = -45, max_light_pitch = 45;
};

// An on-screen zoom button, for touch panels that cannot pinch: a rectangle in window pixels.
struct ZoomButton {
  float x = 0, y = 0, width = 0, height = 0;
  bool zoom_in = true;
  bool contains(float px, float py) const { return px >= x && px < x + width && py >= y && py < y + height; }
};

// The operator's way out of the locked-down kiosk: exactly these modifiers held and this key pressed.
struct QuitChord {
  Key key = Key::kQ;
  int code = 0;  // the platform's key code when key == Key::kOther
  unsigned modifiers = kControl | kAlt | kShift;
};

struct InteractionSettings {
  Pose home;
  PoseLimits limits;

  // Attract mode: a slow turntable. 5.6°/s is one turn in about 64 s (issue 5); negative turns the other way.
  // With limited yaw the piece swings between the limits instead.
  double attract_speed_deg_s = 5.6;
  double spin_ease_in_s = 2.0;     // the spin's angular velocity rises from 0 to full over this (smoothstep)
  double resume_delay_s = 3.0;     // no input for this long: the spin resumes from the current pose
  double idle_timeout_s = 90.0;    // no input for this long: back home, attract again
  double return_duration_s = 3.0;  // the eased glide home (also the Home key's); half a turn peaks at 90°/s

  // Gestures.
  double drag_deg_per_px = 0.25;       // primary drag: piece yaw and pitch
  double light_deg_per_px = 0.25;      // secondary or two-finger drag: the light
  double wheel_zoom_per_notch = 0.1;   // each notch in divides the distance by 1 + this
  double pinch_zoom_exponent = 1.0;    // distance scales as (finger separation ratio)^-this
  double key_turn_deg_s = 60;          // arrows held: piece (or light, after L)
  double key_zoom_per_s = 0.7;         // +/- held: distance scales by e^(∓this) per second
  double button_zoom_step = 0.15;      // a zoom-button tap: distance divided (in) or multiplied (out) by 1+this
  double button_repeat_delay_s = 0.4;  // then, while held longer than this, zooming continues...
  double button_zoom_per_s = 0.7;      // ...at e^(∓this) per second
  std::vector<ZoomButton> zoom_buttons;

  QuitChord quit;
};

// The settings' own consistency (ranges, home inside the limits, timing order): one line naming the setting.
Status check_settings(const InteractionSettings& settings);

// `pose` with every coordinate inside the limits (and a turntable's yaw wrapped into [-180, 180)).
Pose clamp_pose(Pose pose, const PoseLimits& limits);

// An angle in [-180, 180).
double wrap_degrees(double degrees);

}  // namespace urushi
