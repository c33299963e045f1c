// The kiosk's behaviour in time: the attract turntable, the visitor's control, the resumed spin and the idle
// return home (issue 5). Driven by an external clock: the kiosk calls update(now, events) once a frame with
// its real clock, the tests with a fake one, and the result depends only on the event times and `now`, never
// on how the time was cut into frames (up to float rounding of the summed drags and held keys; the automatic
// motions are closed forms of time, so those are bit-identical at any frame rate).
//
// clang-format off
//        any visitor input              no input for resume_delay_s, nothing held
//   kAttract ──────► kInteractive ───────────────────────────────────────► kSpinning
//      ▲               ▲    │ no input for idle_timeout_s while                 │ no input for
//      │               │    │ something is held (a stuck finger)                │ idle_timeout_s
//      │               │    └──────────────────────────────────────► kReturning ◄┘
//      │               └──────────── any visitor input ─────────────────┤
//      └─────────────────────── after return_duration_s ─────────────────┘
// clang-format on
//
// Motions, all without a jump in the pose:
// - spin: the yaw's velocity eases in from 0 over spin_ease_in_s T with a smoothstep, whose integral is a
//   closed form: yaw(t) = start + speed·T·(x³ − x⁴/2) for x = (t − t0)/T ≤ 1, then linear. With limited yaw
//   the spin swings between the limits (a triangle wave of the unlimited angle).
// - return: every coordinate glides home along a cubic Hermite curve over return_duration_s, starting with
//   the spin's yaw velocity (no kink when the spin hands over) and arriving with zero velocity; a turntable
//   turns the shorter way round. At the end the pose is set to home exactly and every gesture, key and mode
//   is forgotten, so a machine that has cycled behaves bit for bit like one started at that moment.
// - Home key: the same glide, from rest, while staying interactive; any gesture cancels it.
// Visitor input is every event but kResize and kClose; it stops the automatic motion where it is. Nothing
// ever quits except the operator's chord (reported, never acted on here); kClose is reported too, for an
// unlocked kiosk to honour. Long frames cannot skip states or overshoot: update() walks every deadline in
// order and every pose it produces is clamped to the limits.
#pragma once

#include <span>
#include <vector>

#include "core/interaction/gestures.h"
#include "core/interaction/input.h"
#include "core/interaction/settings.h"

namespace urushi {

enum class InteractionState { kAttract, kInteractive, kSpinning, kReturning };
const char* state_name(InteractionState state);

struct StateChange {
  double time_s;
  InteractionState from, to;
};

struct InteractionFrame {
  Pose pose;
  InteractionState state = InteractionState::kAttract;
  double auto_yaw_velocity = 0;      // °/s of the spin or glide now; 0 while the visitor is in control
  bool light_moved = false;          // the light's offset differs from the previous frame's (sphere maps are stale)
  bool quit_requested = false;       // the operator's chord was pressed
  bool close_requested = false;      // the window manager asked to close (a locked kiosk ignores it)
  bool overlay_toggled = false;      // the frame-time overlay key was pressed (odd count: toggle)
  std::vector<StateChange> changes;  // in time order, every state this update passed through
};

class Interaction {
 public:
  // `settings` must pass check_settings(). The machine starts at home in kAttract at `start_time_s`.
  Interaction(InteractionSettings settings, double start_time_s);

  // Advances to `now_s`, applying `events` in order at their times (clamped into [previous now, now_s]: a
  // platform's event stamps may jitter). A clock that runs backwards is held at the latest time seen.
  const InteractionFrame& update(double now_s, std::span<const InputEvent> events);

  const Pose& pose() const { return pose_; }
  InteractionState state() const { return state_; }
  double time() const { return time_; }
  bool light_mode() const { return gestures_.light_mode(); }
  const InteractionSettings& settings() const { return settings_; }
  // The kiosk may lay its zoom buttons out again after a resize.
  void set_zoom_buttons(std::vector<ZoomButton> buttons);

 private:
  struct Glide {
    bool active = false;
    double start = 0;
    Pose from;
    double yaw_velocity = 0;  // °/s at the start
  };

  void advance_to(double t);
  double next_deadline() const;
  void move_to(double t);  // no event and no deadline in (time_, t]
  void reach_deadline(double t);
  void apply(const InputEvent& event, double t);
  void change_state(InteractionState to, double t);
  void start_spin(double t);
  void start_glide(double t, double yaw_velocity);
  void enter_attract(double t);

  double spin_phase(double t) const;  // the unlimited spin angle
  double spin_yaw(double t) const;
  double spin_velocity(double t) const;
  Pose glide_pose(double t) const;
  double glide_velocity(double t) const;

  InteractionSettings settings_;
  Gestures gestures_;
  Pose pose_;
  InteractionState state_ = InteractionState::kAttract;
  double time_ = 0;
  double last_input_ = 0;
  double spin_start_ = 0, spin_phase0_ = 0;
  Glide glide_;
  InteractionFrame frame_;
};

}  // namespace urushi
