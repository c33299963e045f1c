#include "core/room/builtin_rooms.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "core/room/environment_map.h"

namespace urushi {
namespace {

// A rectangle of light on one face of the room, in the face's two in-plane coordinates (metres), with a soft
// edge: a diffuser's glow falls off over a few centimetres, and a hard edge would alias in the panorama.
struct Panel {
  int face;  // 0 floor, 1 ceiling, 2 −x wall, 3 +x wall, 4 −z wall, 5 +z wall
  float a0, a1, b0, b1;
  glm::vec3 radiance;
};

struct Room {
  glm::vec3 min, max;                                           // the box about the piece at the origin
  glm::vec3 floor_colour, ceiling_colour, wall_low, wall_high;  // radiance; walls graded from floor to ceiling
  std::vector<Panel> panels;
  float edge = 0.08f;
};

float smooth_inside(float x, float lo, float hi, float edge) {
  const auto ramp = [edge](float t) {
    const float s = std::clamp(t / edge + 0.5f, 0.0f, 1.0f);
    return s * s * (3.0f - 2.0f * s);
  };
  return ramp(x - lo) * ramp(hi - x);
}

glm::vec3 shade(const Room& room, const glm::vec3& d) {
  // The nearest face the ray from the origin leaves the box through.
  float t = 1e30f;
  int face = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (d[axis] == 0.0f) continue;
    const float bound = d[axis] > 0.0f ? room.max[axis] : room.min[axis];
    const float ta = bound / d[axis];
    if (ta < t) {
      t = ta;
      face = axis == 1 ? (d.y > 0.0f ? 1 : 0) : axis == 0 ? (d.x > 0.0f ? 3 : 2) : (d.z > 0.0f ? 5 : 4);
    }
  }
  const glm::vec3 p = t * d;
  glm::vec3 base;
  float a, b;
  if (face <= 1) {
    base = face == 0 ? room.floor_colour : room.ceiling_colour;
    a = p.x;
    b = p.z;
  } else {
    const float h = std::clamp((p.y - room.min.y) / (room.max.y - room.min.y), 0.0f, 1.0f);
    base = glm::mix(room.wall_low, room.wall_high, h * h);
    a = face <= 3 ? p.z : p.x;
    b = p.y;
  }
  glm::vec3 out = base;
  for (const Panel& panel : room.panels)
    if (panel.face == face)
      out += panel.radiance * smooth_inside(a, panel.a0, panel.a1, room.edge) *
             smooth_inside(b, panel.b0, panel.b1, room.edge);
  return out;
}

Room gallery() {
  Room r;
  r.min = {-4.0f, -1.0f, -4.0f};
  r.max = {4.0f, 2.4f, 4.0f};
  r.floor_colour = glm::vec3(0.9f, 0.7f, 0.5f) * 0.03f;
  r.ceiling_colour = glm::vec3(1.0f, 0.97f, 0.92f) * 0.10f;
  r.wall_low = glm::vec3(1.0f, 0.96f, 0.9f) * 0.04f;
  r.wall_high = glm::vec3(1.0f, 0.96f, 0.9f) * 0.14f;
  const glm::vec3 panel = glm::vec3(1.0f, 0.96f, 0.9f) * 3.0f;
  for (float x : {-2.6f, 0.0f, 2.6f})
    for (float z : {-2.6f, 0.0f, 2.6f}) r.panels.push_back({1, x - 0.6f, x + 0.6f, z - 0.6f, z + 0.6f, panel});
  return r;
}

Room studio() {
  Room r;
  r.min = {-3.0f, -1.0f, -3.0f};
  r.max = {3.0f, 2.5f, 3.0f};
  r.floor_colour = glm::vec3(0.05f);
  r.ceiling_colour = glm::vec3(0.004f);
  r.wall_low = r.wall_high = glm::vec3(0.006f);
  r.edge = 0.03f;
  r.panels.push_back({3, -0.2f, 2.2f, -0.3f, 1.9f, glm::vec3(1.0f, 0.97f, 0.92f) * 8.0f});  // key, right and front
  r.panels.push_back({2, -1.2f, 1.2f, 0.0f, 1.5f, glm::vec3(0.9f, 0.95f, 1.0f) * 2.0f});    // fill strip, left
  r.panels.push_back({1, -0.8f, 0.8f, -0.8f, 0.8f, glm::vec3(1.0f) * 4.0f});                // overhead
  return r;
}

}  // namespace

ImageRgbaF make_builtin_room(std::string_view name) {
  assert(is_builtin_environment(name));
  const Room room = name == "studio" ? studio() : gallery();
  const int w = kBuiltinRoomWidth, h = w / 2;
  ImageRgbaF picture(w, h);
  constexpr int kSub = 3;  // 3×3 samples a texel: the panels' edges anti-aliased
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      glm::vec3 sum(0.0f);
      for (int j = 0; j < kSub; ++j)
        for (int i = 0; i < kSub; ++i) {
          const float u = (static_cast<float>(x) + (static_cast<float>(i) + 0.5f) / kSub) / static_cast<float>(w);
          const float v = (static_cast<float>(y) + (static_cast<float>(j) + 0.5f) / kSub) / static_cast<float>(h);
          sum += shade(room, EnvironmentMap::direction_of(u, v));
        }
      sum /= static_cast<float>(kSub * kSub);
      picture.at(x, y) = {sum.r, sum.g, sum.b, 1.0f};
    }
  // Scaled to an irradiance of luminance 1 on a surface facing up (the header's why).
  const glm::vec3 e = EnvironmentMap(picture, 0.0f, 1.0f).irradiance({0.0f, 1.0f, 0.0f});
  const float scale = 1.0f / (0.2126f * e.r + 0.7152f * e.g + 0.0722f * e.b);
  for (RgbaF& p : picture.pixels()) {
    p.r *= scale;
    p.g *= scale;
    p.b *= scale;
  }
  return picture;
}

}  // namespace urushi
