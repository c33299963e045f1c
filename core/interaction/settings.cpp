#include "core/interaction/settings.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace urushi {

namespace {

Error bad(const std::string& setting, const std::string& problem) {
  return error_at("interaction settings", setting + " " + problem);
}

}  // namespace

double wrap_degrees(double degrees) {
  double wrapped = std::fmod(degrees + 180.0, 360.0);
  if (wrapped < 0) wrapped += 360.0;
  return wrapped - 180.0;
}

Pose clamp_pose(Pose pose, const PoseLimits& limits) {
  pose.yaw = limits.yaw_limited ? std::clamp(pose.yaw, limits.min_yaw, limits.max_yaw) : wrap_degrees(pose.yaw);
  pose.pitch = std::clamp(pose.pitch, limits.min_pitch, limits.max_pitch);
  pose.distance = std::clamp(pose.distance, limits.min_distance, limits.max_distance);
  pose.light_yaw = std::clamp(pose.light_yaw, -limits.max_light_yaw, limits.max_light_yaw);
  pose.light_pitch = std::clamp(pose.light_pitch, limits.min_light_pitch, limits.max_light_pitch);
  return pose;
}

Status check_settings(const InteractionSettings& s) {
  const PoseLimits& l = s.limits;
  const double numbers[] = {s.home.yaw,
                            s.home.pitch,
                            s.home.distance,
                            s.home.light_yaw,
                            s.home.light_pitch,
                            l.min_yaw,
                            l.max_yaw,
                            l.min_pitch,
                            l.max_pitch,
                            l.min_distance,
                            l.max_distance,
                            l.max_light_yaw,
                            l.min_light_pitch,
                            l.max_light_pitch,
                            s.attract_speed_deg_s,
                            s.spin_ease_in_s,
                            s.resume_delay_s,
                            s.idle_timeout_s,
                            s.return_duration_s,
                            s.drag_deg_per_px,
                            s.light_deg_per_px,
                            s.wheel_zoom_per_notch,
                            s.pinch_zoom_exponent,
                            s.key_turn_deg_s,
                            s.key_zoom_per_s,
                            s.button_zoom_step,
                            s.button_repeat_delay_s,
                            s.button_zoom_per_s};
  for (double n : numbers)
    if (!std::isfinite(n)) return bad("every value", "must be a finite number");

  if (l.yaw_limited && !(l.min_yaw <= l.max_yaw)) return bad("yaw limits", "need min <= max");
  if (l.yaw_limited && (l.min_yaw < -180 || l.max_yaw > 180))
    return bad("yaw limits", "must lie in [-180, 180] (leave yaw unlimited for a turntable)");
  if (!(l.min_pitch <= l.max_pitch) || l.min_pitch < -89 || l.max_pitch > 89)
    return bad("pitch limits", "need -89 <= min <= max <= 89");
  if (!(0 < l.min_distance && l.min_distance <= l.max_distance)) return bad("distance limits", "need 0 < min <= max");
  if (!(0 <= l.max_light_yaw && l.max_light_yaw <= 180)) return bad("light yaw limit", "must lie in [0, 180]");
  if (!(l.min_light_pitch <= l.max_light_pitch) || l.min_light_pitch < -89 || l.max_light_pitch > 89)
    return bad("light pitch limits", "need -89 <= min <= max <= 89");
  // Exact comparison: the idle reset restores home bit for bit, so home must be a pose the limits allow.
  if (!(clamp_pose(s.home, l) == s.home))
    return bad("home pose", "lies outside the orbit, zoom or light limits (a turntable's yaw: [-180, 180))");

  if (s.spin_ease_in_s < 0) return bad("spin ease-in", "must be >= 0 s");
  if (s.resume_delay_s < 0) return bad("resume delay", "must be >= 0 s");
  if (!(s.idle_timeout_s > s.resume_delay_s)) return bad("idle timeout", "must be longer than the resume delay");
  if (s.return_duration_s < 0) return bad("return duration", "must be >= 0 s");
  if (s.drag_deg_per_px < 0 || s.light_deg_per_px < 0 || s.wheel_zoom_per_notch < 0 || s.pinch_zoom_exponent < 0 ||
      s.key_turn_deg_s < 0 || s.key_zoom_per_s < 0 || s.button_zoom_step < 0 || s.button_repeat_delay_s < 0 ||
      s.button_zoom_per_s < 0)
    return bad("gesture sensitivities", "must be >= 0");
  for (const ZoomButton& b : s.zoom_buttons)
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !(b.width > 0) || !(b.height > 0) || !std::isfinite(b.width) ||
        !std::isfinite(b.height))
      return bad("zoom button", "needs a finite position and a positive width and height");
  if ((s.quit.modifiers & (kControl | kAlt | kSuper)) == 0)
    return bad("quit chord", "needs Control, Alt or Super, so that a visitor's keyboard cannot quit");
  if (s.quit.modifiers & ~(kShift | kControl | kAlt | kSuper)) return bad("quit chord", "has unknown modifier bits");
  return {};
}

}  // namespace urushi
