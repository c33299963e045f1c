#include "core/interaction/gestures.h"

#include <algorithm>
#include <cmath>

namespace urushi {

namespace {

// Pinch separations below this many pixels are noise (two touch points reported on top of each other) and
// would make the ratio explode.
constexpr float kMinSeparationPx = 8.0f;

}  // namespace

int Gestures::pointers_down() const {
  return static_cast<int>(std::count_if(pointers_.begin(), pointers_.end(), [](const Pointer& p) { return p.down; }));
}

bool Gestures::anything_held() const {
  return pointers_down() > 0 || left_ || right_ || up_ || down_ || plus_ || minus_;
}

void Gestures::zoom(const InteractionSettings& s, Pose& pose, double log_factor) {
  pose.distance = std::clamp(pose.distance * std::exp(log_factor), s.limits.min_distance, s.limits.max_distance);
}

void Gestures::apply(const InteractionSettings& s, const InputEvent& event, double t, Pose& pose) {
  switch (event.kind) {
    case InputEvent::Kind::kPointerDown:
      pointer_down(s, event.pointer, event.x, event.y, t, pose);
      break;
    case InputEvent::Kind::kPointerMove:
      pointer_move(s, event.pointer, event.x, event.y, pose);
      break;
    case InputEvent::Kind::kPointerUp:
      pointer_up(event.pointer);
      break;
    case InputEvent::Kind::kScroll:
      // Log-space, so a notch in and a notch out cancel exactly and a huge offset just reaches a limit.
      zoom(s, pose, -static_cast<double>(event.y) * std::log1p(s.wheel_zoom_per_notch));
      break;
    case InputEvent::Kind::kKeyDown:
      key(event.key, true);
      break;
    case InputEvent::Kind::kKeyUp:
      key(event.key, false);
      break;
    case InputEvent::Kind::kResize:
    case InputEvent::Kind::kClose:
      break;
  }
  pose = clamp_pose(pose, s.limits);
}

void Gestures::pointer_down(const InteractionSettings& s, int id, float x, float y, double t, Pose& pose) {
  if (id < 0 || id >= kMaxPointers) return;
  Pointer& p = pointers_[id];
  const bool was_down = p.down;
  p = {true, x, y};
  if (was_down) return;  // a repeated down: only the position is news
  const int count = pointers_down();
  if (count == 1) {
    button_ = -1;
    if (id == 0)
      for (std::size_t b = 0; b < s.zoom_buttons.size(); ++b)
        if (s.zoom_buttons[b].contains(x, y)) button_ = static_cast<int>(b);
    if (button_ >= 0) {
      mode_ = Mode::kButton;
      button_down_t_ = t;
      const double step = std::log1p(s.button_zoom_step);
      zoom(s, pose, s.zoom_buttons[button_].zoom_in ? -step : step);
    } else {
      mode_ = id == 0 ? Mode::kRotate : Mode::kLight;
    }
  } else if (count == 2 && (mode_ == Mode::kRotate || mode_ == Mode::kLight) && pointers_[0].down &&
             pointers_[1].down) {
    mode_ = Mode::kTwoFinger;
    const float dx = pointers_[1].x - pointers_[0].x, dy = pointers_[1].y - pointers_[0].y;
    separation_ = std::max(std::hypot(dx, dy), kMinSeparationPx);
    centroid_x_ = 0.5f * (pointers_[0].x + pointers_[1].x);
    centroid_y_ = 0.5f * (pointers_[0].y + pointers_[1].y);
  } else if (mode_ != Mode::kButton) {
    mode_ = Mode::kEnded;
  }
}

void Gestures::pointer_move(const InteractionSettings& s, int id, float x, float y, Pose& pose) {
  if (id < 0 || id >= kMaxPointers) return;
  Pointer& p = pointers_[id];
  if (!p.down) {
    // Its down was lost (or forgotten by an idle reset while a finger rested on the panel): track it from
    // here, without a jump, as the start of a gesture if nothing else is going on.
    p = {true, x, y};
    if (pointers_down() == 1)
      mode_ = id == 0 ? Mode::kRotate : Mode::kLight;
    else if (mode_ != Mode::kButton)
      mode_ = Mode::kEnded;
    return;
  }
  const double dx = x - p.x, dy = y - p.y;
  p.x = x;
  p.y = y;
  if (mode_ == Mode::kRotate && id == 0) {
    pose.yaw += dx * s.drag_deg_per_px;
    pose.pitch += dy * s.drag_deg_per_px;
  } else if (mode_ == Mode::kLight && id == 1) {
    pose.light_yaw += dx * s.light_deg_per_px;
    pose.light_pitch -= dy * s.light_deg_per_px;  // up the screen raises the light
  } else if (mode_ == Mode::kTwoFinger && id <= 1) {
    const float sx = pointers_[1].x - pointers_[0].x, sy = pointers_[1].y - pointers_[0].y;
    const float separation = std::max(std::hypot(sx, sy), kMinSeparationPx);
    const float cx = 0.5f * (pointers_[0].x + pointers_[1].x), cy = 0.5f * (pointers_[0].y + pointers_[1].y);
    // Fingers apart = closer: the distance follows the separation ratio, so pinching back restores it.
    zoom(s, pose, s.pinch_zoom_exponent * std::log(static_cast<double>(separation_) / separation));
    pose.light_yaw += (cx - centroid_x_) * s.light_deg_per_px;
    pose.light_pitch -= (cy - centroid_y_) * s.light_deg_per_px;
    separation_ = separation;
    centroid_x_ = cx;
    centroid_y_ = cy;
  }
}

void Gestures::pointer_up(int id) {
  if (id < 0 || id >= kMaxPointers || !pointers_[id].down) return;
  pointers_[id].down = false;
  if (pointers_down() == 0) {
    mode_ = Mode::kNone;
    button_ = -1;
  } else if (mode_ != Mode::kButton || id == 0) {
    mode_ = Mode::kEnded;
  }
}

void Gestures::key(Key key, bool down) {
  switch (key) {
    case Key::kLeft:
      left_ = down;
      break;
    case Key::kRight:
      right_ = down;
      break;
    case Key::kUp:
      up_ = down;
      break;
    case Key::kDown:
      down_ = down;
      break;
    case Key::kPlus:
      plus_ = down;
      break;
    case Key::kMinus:
      minus_ = down;
      break;
    case Key::kLight:
      if (down) light_mode_ = !light_mode_;
      break;
    case Key::kEscape:
      if (down) light_mode_ = false;
      break;
    default:
      break;
  }
}

void Gestures::integrate(const InteractionSettings& s, double t0, double t1, Pose& pose) const {
  const double dt = t1 - t0;
  if (!(dt > 0)) return;
  const double across = (right_ ? 1.0 : 0.0) - (left_ ? 1.0 : 0.0);
  const double along = (down_ ? 1.0 : 0.0) - (up_ ? 1.0 : 0.0);  // screen y, as a drag downwards
  const double turn = s.key_turn_deg_s * dt;
  if (light_mode_) {
    pose.light_yaw += across * turn;
    pose.light_pitch -= along * turn;
  } else {
    pose.yaw += across * turn;
    pose.pitch += along * turn;
  }
  const double in = (plus_ ? 1.0 : 0.0) - (minus_ ? 1.0 : 0.0);
  double log_factor = -in * s.key_zoom_per_s * dt;
  if (mode_ == Mode::kButton && button_ >= 0 && button_ < static_cast<int>(s.zoom_buttons.size())) {
    // Only the part of [t0, t1] after the repeat delay zooms, wherever the frame boundaries fall.
    const double held = t1 - std::max(t0, button_down_t_ + s.button_repeat_delay_s);
    if (held > 0) log_factor += (s.zoom_buttons[button_].zoom_in ? -1.0 : 1.0) * s.button_zoom_per_s * held;
  }
  if (log_factor != 0) zoom(s, pose, log_factor);
  pose = clamp_pose(pose, s.limits);
}

}  // namespace urushi
