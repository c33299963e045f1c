// What the visitor's hands and keys are doing, and how that moves the pose. Pointer gestures change the pose
// by how far the pointer moved (so they are frame-rate independent by construction); held keys and zoom
// buttons change it at a rate per second, integrated by the caller between event times.
//
// A gesture is decided when the first pointer goes down and lasts until every pointer is up again:
// clang-format off
//   pointer 0 alone on a zoom button    a tap zooms one step; held past the repeat delay, zooming continues
//   pointer 0 alone elsewhere           drag rotates the piece (yaw, pitch)
//   pointer 1 alone (secondary button)  drag moves the light
//   pointers 0 and 1 (two fingers)      pinch zooms (separation), the two fingers' centroid moves the light
// clang-format on
// When one of two fingers lifts, the other does nothing until it lifts too, so the piece never jumps to a
// finger that was resting. InputEvent cannot tell a mouse's secondary button from a second finger, so both
// buttons of a mouse pressed together count as two fingers. More than two pointers end the gesture.
// Keys: arrows act as a drag in their direction (on the light after L, until L again or Escape), + and -
// zoom while held. Home, the overlay key and the quit chord are the state machine's (interaction.h).
#pragma once

#include <array>

#include "core/interaction/input.h"
#include "core/interaction/settings.h"

namespace urushi {

class Gestures {
 public:
  // Applies one event at time `t` (the caller's clock), changing `pose` within the limits.
  void apply(const InteractionSettings& settings, const InputEvent& event, double t, Pose& pose);
  // Moves `pose` by whatever is held from t0 to t1 (no events in between).
  void integrate(const InteractionSettings& settings, double t0, double t1, Pose& pose) const;

  // A pointer or a turning/zooming key is down: the visitor is holding the piece, so the spin waits.
  bool anything_held() const;
  bool light_mode() const { return light_mode_; }
  // Forgets every pointer, key and mode, as if the kiosk had just started.
  void reset() { *this = Gestures(); }

 private:
  enum class Mode { kNone, kRotate, kLight, kTwoFinger, kButton, kEnded };
  static constexpr int kMaxPointers = 10;
  struct Pointer {
    bool down = false;
    float x = 0, y = 0;
  };

  void pointer_down(const InteractionSettings& s, int id, float x, float y, double t, Pose& pose);
  void pointer_move(const InteractionSettings& s, int id, float x, float y, Pose& pose);
  void pointer_up(int id);
  void key(Key key, bool down);
  int pointers_down() const;
  static void zoom(const InteractionSettings& s, Pose& pose, double log_factor);  // distance *= e^log_factor

  Mode mode_ = Mode::kNone;
  std::array<Pointer, kMaxPointers> pointers_{};
  int button_ = -1;  // the zoom button pressed, kButton
  double button_down_t_ = 0;
  float separation_ = 0, centroid_x_ = 0, centroid_y_ = 0;  // the two fingers', kTwoFinger
  bool left_ = false, right_ = false, up_ = false, down_ = false, plus_ = false, minus_ = false;
  bool light_mode_ = false;
};

}  // namespace urushi
