#include "core/interaction/interaction.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace urushi {

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

// The smoothstep 3x² − 2x³ and its integral x³ − x⁴/2 (which is 1/2 at x = 1).
double smoothstep(double x) {
  return x * x * (3.0 - 2.0 * x);
}
double smoothstep_integral(double x) {
  return x * x * x * (1.0 - 0.5 * x);
}

// The unlimited angle folded into [lo, hi] as a triangle wave, and the direction it is moving there.
double fold(double angle, double lo, double hi, double* direction) {
  const double span = hi - lo;
  if (span <= 0) {
    if (direction) *direction = 0;
    return lo;
  }
  double u = std::fmod(angle - lo, 2.0 * span);
  if (u < 0) u += 2.0 * span;
  if (direction) *direction = u < span ? 1.0 : -1.0;
  return u <= span ? lo + u : lo + 2.0 * span - u;
}

bool is_visitor_input(InputEvent::Kind kind) {
  return kind != InputEvent::Kind::kResize && kind != InputEvent::Kind::kClose;
}

// Events that take the pose into the visitor's hands, cancelling a Home glide.
bool moves_pose(const InputEvent& e) {
  switch (e.kind) {
    case InputEvent::Kind::kPointerDown:
    case InputEvent::Kind::kPointerMove:
    case InputEvent::Kind::kScroll:
      return true;
    case InputEvent::Kind::kKeyDown:
      return e.key == Key::kLeft || e.key == Key::kRight || e.key == Key::kUp || e.key == Key::kDown ||
             e.key == Key::kPlus || e.key == Key::kMinus;
    default:
      return false;
  }
}

}  // namespace

const char* state_name(InteractionState state) {
  switch (state) {
    case InteractionState::kAttract:
      return "attract";
    case InteractionState::kInteractive:
      return "interactive";
    case InteractionState::kSpinning:
      return "spinning";
    case InteractionState::kReturning:
      return "returning";
  }
  return "?";
}

Interaction::Interaction(InteractionSettings settings, double start_time_s) : settings_(std::move(settings)) {
  assert(check_settings(settings_).ok());
  time_ = start_time_s;
  enter_attract(start_time_s);
  frame_.pose = pose_;
}

void Interaction::set_zoom_buttons(std::vector<ZoomButton> buttons) {
  settings_.zoom_buttons = std::move(buttons);
}

void Interaction::enter_attract(double t) {
  // Everything a visitor could have left behind is reset here; only the clock and the settings remain.
  state_ = InteractionState::kAttract;
  pose_ = settings_.home;
  gestures_.reset();
  glide_ = Glide{};
  last_input_ = t;
  spin_start_ = t;
  spin_phase0_ = settings_.home.yaw;
}

void Interaction::start_spin(double t) {
  spin_start_ = t;
  spin_phase0_ = pose_.yaw;  // on the rising branch of the fold, which the positive direction continues
}

void Interaction::start_glide(double t, double yaw_velocity) {
  glide_ = Glide{true, t, pose_, yaw_velocity};
}

double Interaction::spin_phase(double t) const {
  const double tau = std::max(0.0, t - spin_start_), ease = settings_.spin_ease_in_s,
               speed = settings_.attract_speed_deg_s;
  if (tau >= ease) return spin_phase0_ + speed * (0.5 * ease + (tau - ease));
  return spin_phase0_ + speed * ease * smoothstep_integral(tau / ease);
}

double Interaction::spin_yaw(double t) const {
  const PoseLimits& l = settings_.limits;
  const double phase = spin_phase(t);
  return l.yaw_limited ? fold(phase, l.min_yaw, l.max_yaw, nullptr) : wrap_degrees(phase);
}

double Interaction::spin_velocity(double t) const {
  const double tau = std::max(0.0, t - spin_start_), ease = settings_.spin_ease_in_s;
  double v = settings_.attract_speed_deg_s * (tau >= ease ? 1.0 : smoothstep(tau / ease));
  if (settings_.limits.yaw_limited) {
    double direction;
    fold(spin_phase(t), settings_.limits.min_yaw, settings_.limits.max_yaw, &direction);
    v *= direction;
  }
  return v;
}

// Cubic Hermite from (glide_.from, v0) to (home, 0): h01(s) = 3s² − 2s³ for the way, h10(s) = s³ − 2s² + s
// for the start velocity. Only the yaw has a start velocity; the rest starts from rest (plain smoothstep).
Pose Interaction::glide_pose(double t) const {
  const double duration = settings_.return_duration_s;
  const double s = duration > 0 ? std::clamp((t - glide_.start) / duration, 0.0, 1.0) : 1.0;
  if (s >= 1.0) return settings_.home;
  const Pose& a = glide_.from;
  const Pose& b = settings_.home;
  const double h01 = smoothstep(s), h10 = s * (s * (s - 2.0) + 1.0);
  const double yaw_way = settings_.limits.yaw_limited ? b.yaw - a.yaw : wrap_degrees(b.yaw - a.yaw);
  Pose p;
  p.yaw = a.yaw + yaw_way * h01 + duration * glide_.yaw_velocity * h10;
  p.pitch = a.pitch + (b.pitch - a.pitch) * h01;
  p.distance = a.distance + (b.distance - a.distance) * h01;
  p.light_yaw = a.light_yaw + (b.light_yaw - a.light_yaw) * h01;
  p.light_pitch = a.light_pitch + (b.light_pitch - a.light_pitch) * h01;
  return clamp_pose(p, settings_.limits);
}

double Interaction::glide_velocity(double t) const {
  const double duration = settings_.return_duration_s;
  if (!glide_.active || duration <= 0) return 0;
  const double s = std::clamp((t - glide_.start) / duration, 0.0, 1.0);
  const double yaw_way = settings_.limits.yaw_limited ? settings_.home.yaw - glide_.from.yaw
                                                      : wrap_degrees(settings_.home.yaw - glide_.from.yaw);
  const double dh01 = 6.0 * s * (1.0 - s), dh10 = s * (3.0 * s - 4.0) + 1.0;
  return yaw_way * dh01 / duration + glide_.yaw_velocity * dh10;
}

double Interaction::next_deadline() const {
  const double glide_end = glide_.start + settings_.return_duration_s;
  switch (state_) {
    case InteractionState::kAttract:
      return kNever;
    case InteractionState::kSpinning:
      return last_input_ + settings_.idle_timeout_s;
    case InteractionState::kReturning:
      return glide_end;
    case InteractionState::kInteractive: {
      const double timer =
          gestures_.anything_held() ? last_input_ + settings_.idle_timeout_s : last_input_ + settings_.resume_delay_s;
      return glide_.active ? std::min(glide_end, timer) : timer;
    }
  }
  return kNever;
}

void Interaction::move_to(double t) {
  switch (state_) {
    case InteractionState::kAttract:
    case InteractionState::kSpinning:
      pose_.yaw = spin_yaw(t);
      break;
    case InteractionState::kReturning:
      pose_ = glide_pose(t);
      break;
    case InteractionState::kInteractive:
      if (glide_.active)
        pose_ = glide_pose(t);
      else
        gestures_.integrate(settings_, time_, t, pose_);
      break;
  }
  time_ = t;
}

void Interaction::reach_deadline(double t) {
  const double glide_end = glide_.start + settings_.return_duration_s;
  switch (state_) {
    case InteractionState::kAttract:
      break;
    case InteractionState::kSpinning:
      change_state(InteractionState::kReturning, t);
      start_glide(t, spin_velocity(t));
      break;
    case InteractionState::kReturning:
      change_state(InteractionState::kAttract, t);
      enter_attract(t);
      break;
    case InteractionState::kInteractive:
      if (glide_.active && glide_end <= t) {
        pose_ = settings_.home;
        glide_ = Glide{};
      } else if (gestures_.anything_held()) {
        // A finger or key held without a single event for the whole idle timeout is not a visitor: go home.
        gestures_.reset();
        change_state(InteractionState::kReturning, t);
        start_glide(t, 0.0);
      } else {
        change_state(InteractionState::kSpinning, t);
        start_spin(t);
      }
      break;
  }
}

void Interaction::advance_to(double t) {
  // At most a handful of deadlines fall in one step (interactive → spinning → returning → attract); each is
  // reached at its own time, so a 2 s or 200 s frame passes through the same states as 60 small ones.
  for (;;) {
    const double deadline = next_deadline();
    if (deadline > t) break;
    if (deadline > time_) move_to(deadline);
    reach_deadline(std::max(deadline, time_));
  }
  if (t > time_) move_to(t);
}

void Interaction::change_state(InteractionState to, double t) {
  frame_.changes.push_back({t, state_, to});
  state_ = to;
}

void Interaction::apply(const InputEvent& event, double t) {
  if (event.kind == InputEvent::Kind::kClose) {
    frame_.close_requested = true;
    return;
  }
  if (!is_visitor_input(event.kind)) return;
  if (!std::isfinite(event.x) || !std::isfinite(event.y)) return;  // a broken driver must not poison the pose
  if (event.kind == InputEvent::Kind::kKeyDown) {
    const QuitChord& chord = settings_.quit;
    const unsigned held = event.modifiers & (kShift | kControl | kAlt | kSuper);
    if (event.key == chord.key && (chord.key != Key::kOther || event.code == chord.code) && held == chord.modifiers) {
      frame_.quit_requested = true;
      return;
    }
  }

  last_input_ = t;
  if (state_ != InteractionState::kInteractive) {
    // The visitor takes the piece where it is: the spin or glide stops, the pose stays.
    change_state(InteractionState::kInteractive, t);
    glide_ = Glide{};
  }
  if (event.kind == InputEvent::Kind::kKeyDown && event.key == Key::kHome) {
    start_glide(t, 0.0);
    return;
  }
  if (event.kind == InputEvent::Kind::kKeyDown && event.key == Key::kOverlay)
    frame_.overlay_toggled = !frame_.overlay_toggled;
  if (glide_.active && moves_pose(event)) glide_ = Glide{};
  gestures_.apply(settings_, event, t, pose_);
}

const InteractionFrame& Interaction::update(double now_s, std::span<const InputEvent> events) {
  const Pose before = frame_.pose;
  frame_.changes.clear();
  frame_.quit_requested = frame_.close_requested = frame_.overlay_toggled = false;
  const double now = std::isfinite(now_s) ? std::max(now_s, time_) : time_;
  for (const InputEvent& event : events) {
    const double t = std::isfinite(event.time_s) ? std::clamp(event.time_s, time_, now) : now;
    advance_to(t);
    apply(event, t);
  }
  advance_to(now);
  frame_.pose = pose_;
  frame_.state = state_;
  frame_.light_moved = pose_.light_yaw != before.light_yaw || pose_.light_pitch != before.light_pitch;
  switch (state_) {
    case InteractionState::kAttract:
    case InteractionState::kSpinning:
      frame_.auto_yaw_velocity = spin_velocity(time_);
      break;
    case InteractionState::kReturning:
    case InteractionState::kInteractive:
      frame_.auto_yaw_velocity = glide_velocity(time_);
      break;
  }
  return frame_;
}

}  // namespace urushi
