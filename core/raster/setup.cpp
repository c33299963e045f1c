#include "core/raster/setup.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/base/simd.h"

namespace urushi {
namespace {

// The view volume's planes in the order llvmpipe's draw module clips against them (draw_pipe_clip.c).
// The user clip plane comes after them (draw_pipe_clip.c's plane order: the frustum, then the user planes).
enum ClipPlane : unsigned { kRight, kLeft, kTop, kBottom, kNear, kFar, kUser, kPlaneCount };

// Signed distance of a clip-space point to a plane: negative outside.
float distance(const glm::vec4& c, unsigned plane, const SetupTarget& target) {
  switch (plane) {
    case kUser: {
      const glm::vec4& p = target.user_plane;
      return ((p.x * c.x + p.y * c.y) + p.z * c.z) + p.w * c.w;
    }
    case kRight:
      return c.w - c.x;
    case kLeft:
      return c.x + c.w;
    case kTop:
      return c.w - c.y;
    case kBottom:
      return c.y + c.w;
    case kNear:
      return c.z + c.w;
    default:
      return c.w - c.z;
  }
}

bool finite(const glm::vec4& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
}

ClipVertex lerp(const ClipVertex& from, const ClipVertex& to, float t) {
  ClipVertex v;
  v.clip = from.clip + t * (to.clip - from.clip);
  v.colour = from.colour + t * (to.colour - from.colour);
  for (int u = 0; u < kMaxTextureUnits; ++u) v.tex[u] = from.tex[u] + t * (to.tex[u] - from.tex[u]);
  v.rq = from.rq + t * (to.rq - from.rq);
  return v;
}

std::int32_t snap(float window) {
  return static_cast<std::int32_t>(std::lrint((window - 0.5f) * static_cast<float>(kSubpixelOne)));
}

// ⌊a/256⌋ and ⌈a/256⌉ (C++20's >> on a negative value is an arithmetic shift, which floors).
std::int32_t floor_pixel(std::int32_t a) {
  return a >> kSubpixelBits;
}
std::int32_t ceil_pixel(std::int32_t a) {
  return -((-a) >> kSubpixelBits);
}

// WindowVertex::plane_values of `v` (its window z and 1/w set), zero beyond the layout's last vector.
void set_plane_values(WindowVertex& w, const ClipVertex& v, const AttributeLayout& layout) {
  float* f = w.plane_values;
  const float oow = w.oow;
  f[0] = w.z;
  f[1] = oow;
  int k = 2;
  if (layout.colour)
    for (int c = 0; c < 4; ++c) f[k++] = v.colour[c] * oow;
  for (int u = 0; u < layout.coordinate_count; ++u) {
    const int unit = layout.coordinate_units[u];
    const glm::vec2& st = unit == kRqPair ? v.rq : v.tex[unit];
    f[k++] = st[0] * oow;
    f[k++] = st[1] * oow;
  }
  for (const int end = 4 * layout.value_groups(); k < end; ++k) f[k] = 0.0f;
}

WindowVertex to_window(const glm::vec4& clip, int width, int height) {
  float oow = 1.0f / clip.w;
  float half_w = 0.5f * static_cast<float>(width), half_h = 0.5f * static_cast<float>(height);
  WindowVertex w;
  w.x = clip.x * oow * half_w + half_w;
  w.y = clip.y * oow * half_h + half_h;
  w.z = clip.z * oow * 0.5f + 0.5f;
  w.oow = oow;
  w.fx = snap(w.x);
  w.fy = snap(w.y);
  return w;
}

// Sets up the triangle of three vertices in window coordinates, plane values included.
void emit_window(const WindowVertex* const w[3], const SetupTarget& target, const AttributeLayout& layout,
                 SetupOutput& out) {
  std::int64_t area = std::int64_t{w[1]->fx - w[0]->fx} * (w[2]->fy - w[0]->fy) -
                      std::int64_t{w[2]->fx - w[0]->fx} * (w[1]->fy - w[0]->fy);
  if (area == 0) return;
  bool ccw = area > 0;
  if ((ccw && target.cull_ccw) || (!ccw && target.cull_cw)) return;

  std::int32_t min_x = std::min({w[0]->fx, w[1]->fx, w[2]->fx}), max_x = std::max({w[0]->fx, w[1]->fx, w[2]->fx});
  std::int32_t min_y = std::min({w[0]->fy, w[1]->fy, w[2]->fy}), max_y = std::max({w[0]->fy, w[1]->fy, w[2]->fy});
  const std::int32_t reach = target.samples > 1 ? kMaxSampleOffset : 0;
  const std::int32_t x0 = std::max(0, ceil_pixel(min_x - reach));
  const std::int32_t y0 = std::max(0, ceil_pixel(min_y - reach));
  const std::int32_t x1 = std::min(target.width - 1, floor_pixel(max_x + reach));
  const std::int32_t y1 = std::min(target.height - 1, floor_pixel(max_y + reach));
  if (x0 > x1 || y0 > y1) return;

  // From here on the triangle is kept: build its records in place.
  float* attr;
  TriangleCoverage& tri = out.append(attr);
  tri.x0 = static_cast<std::int16_t>(x0);
  tri.y0 = static_cast<std::int16_t>(y0);
  tri.x1 = static_cast<std::int16_t>(x1);
  tri.y1 = static_cast<std::int16_t>(y1);

  int order[3] = {0, 1, 2};
  if (!ccw) std::swap(order[1], order[2]);
  std::int64_t edge_c[3];
  for (int e = 0; e < 3; ++e) {
    const WindowVertex& a = *w[order[e]];
    const WindowVertex& b = *w[order[(e + 1) % 3]];
    std::int32_t ea = a.fy - b.fy, eb = b.fx - a.fx;
    std::int64_t c = -(std::int64_t{ea} * a.fx + std::int64_t{eb} * a.fy);
    bool inclusive = ea > 0 || (ea == 0 && eb > 0);
    tri.a[e] = ea;
    tri.b[e] = eb;
    edge_c[e] = inclusive ? c : c - 1;
    tri.rem[e] = static_cast<std::uint8_t>(edge_c[e] & (kSubpixelOne - 1));
  }
  // Under 1024 pixels on each side, |a|, |b| < 2^18 and every K over the bounding box (and the 63 pixels a
  // vector of up to 64 lanes, SVE's widest, may overshoot it by, and the pixel more on each side that a
  // multisampled target's box holds) is below (|a| + |b|)·1089 < 2^30.
  constexpr std::int32_t kSmallExtent = 1024 * kSubpixelOne;
  const bool small = max_x - min_x < kSmallExtent && max_y - min_y < kSmallExtent;
  for (int e = 0; e < 3; ++e) {
    tri.k0[e] = small ? static_cast<std::int32_t>((edge_c[e] >> kSubpixelBits) + std::int64_t{tri.a[e]} * x0 +
                                                  std::int64_t{tri.b[e]} * y0)
                      : 0;
  }
  tri.large = small ? kSmall : out.keep_edge_constants(edge_c);

  attr[0] = w[0]->x;
  attr[1] = w[0]->y;
  const float dx1 = w[1]->x - w[0]->x, dy1 = w[1]->y - w[0]->y, dx2 = w[2]->x - w[0]->x, dy2 = w[2]->y - w[0]->y;
  const float det = dx1 * dy2 - dx2 * dy1;
  const float inv_det = det != 0.0f ? 1.0f / det : 0.0f;
  // Every plane is a0 = f0, ax = (d1·dy2 − d2·dy1)·inv_det, ay = (d2·dx1 − d1·dx2)·inv_det with d1 = f1 − f0,
  // d2 = f2 − f0, for four planes per vector: each lane does exactly the scalar operations (there is no FMA
  // to contract them into on the baseline targets), so the planes have the bits a scalar loop gives them.
  // Lane 0 of the first vector is window z; plane p ≥ 1 is stored at attr + 2 + 3(p − 1) as {a0, ax, ay, ·},
  // in increasing order, so that each store's fourth float is overwritten by the next (SetupOutput pads for
  // the last ones).
  using simd::f32x4;
  const int groups = layout.value_groups();
  float* dst = attr + 2 - 3;
  for (int g = 0; g < groups; ++g, dst += 12) {
    f32x4 f0, f1, f2;
    std::memcpy(&f0, w[0]->plane_values + 4 * g, sizeof f0);
    std::memcpy(&f1, w[1]->plane_values + 4 * g, sizeof f1);
    std::memcpy(&f2, w[2]->plane_values + 4 * g, sizeof f2);
    const f32x4 d1 = f1 - f0, d2 = f2 - f0;
    f32x4 a0 = f0, ax = (d1 * dy2 - d2 * dy1) * inv_det, ay = (d2 * dx1 - d1 * dx2) * inv_det, rest = ay;
    simd::transpose4(a0, ax, ay, rest);  // now one plane per vector
    if (g == 0) {
      tri.z = {a0[0], a0[1], a0[2]};
      tri.z.a0 -= tri.z.ax * (w[0]->x - 0.5f) + tri.z.ay * (w[0]->y - 0.5f);  // depth planes start at pixel (0, 0)
    } else {
      std::memcpy(dst, &a0, sizeof a0);
    }
    std::memcpy(dst + 3, &ax, sizeof ax);
    std::memcpy(dst + 6, &ay, sizeof ay);
    std::memcpy(dst + 9, &rest, sizeof rest);
  }
}

// A triangle of the clipped polygon: its vertices are new, so they are projected here.
void emit_clipped(const ClipVertex* v[3], const SetupTarget& target, const AttributeLayout& layout, SetupOutput& out) {
  WindowVertex clipped[3];
  for (int i = 0; i < 3; ++i) {
    clipped[i] = to_window(v[i]->clip, target.width, target.height);
    set_plane_values(clipped[i], *v[i], layout);
  }
  const WindowVertex* w[3] = {&clipped[0], &clipped[1], &clipped[2]};
  emit_window(w, target, layout, out);
}

}  // namespace

unsigned clip_codes(const glm::vec4& clip, const SetupTarget& target) {
  if (!finite(clip)) return kNotFinite;
  unsigned code = 0;
  for (unsigned p = 0; p < kUser; ++p)
    if (distance(clip, p, target) < 0.0f) code |= 1u << p;
  if (target.user_clip && distance(clip, kUser, target) < 0.0f) code |= 1u << kUser;
  return code;
}

glm::vec4 clip_space_plane(const DrawState& state) {
  return glm::transpose(glm::inverse(state.projection)) * state.clip_plane;
}

void project_vertex(ClipVertex& v, const SetupTarget& target, const AttributeLayout& layout) {
  v.clip_codes = clip_codes(v.clip, target);
  if (v.clip_codes != 0) return;
  v.window = to_window(v.clip, target.width, target.height);
  set_plane_values(v.window, v, layout);
}

AttributeLayout::AttributeLayout(const DrawState& state)
    : colour(false),
      units{},
      unit_count(0),
      coordinate_plane{},
      coordinate_units{},
      coordinate_count(0),
      projective_unit(-1) {
  bool any_texture = false;
  for (int u = 0; u < kMaxTextureUnits; ++u) {
    const TextureUnit& unit = state.units[static_cast<std::size_t>(u)];
    if (!unit.texture) continue;
    // The first enabled unit decides whether the primary colour reaches the fragment: REPLACE of an RGBA
    // texture ignores it, so does an INTERPOLATE whose PREVIOUS is a REPLACE.
    if (!any_texture && unit.env != TexEnv::kReplace) colour = true;
    any_texture = true;
    units[unit_count++] = u;
  }
  if (!any_texture) colour = true;
  if (!state.colour_write) colour = false;  // a depth-only draw interpolates window z and 1/w alone
  const int first = 1 + (colour ? 4 : 0);
  int sphere_map = -1;  // the coordinate pair of the first unit with sphere-map texgen
  for (int k = 0; k < unit_count; ++k) {
    const bool texgen = state.units[static_cast<std::size_t>(units[k])].texgen == TexGen::kSphereMap;
    int pair = texgen ? sphere_map : -1;
    if (pair < 0) {
      pair = coordinate_count++;
      coordinate_units[pair] = units[k];
      if (texgen) sphere_map = pair;
      if (state.units[static_cast<std::size_t>(units[k])].texgen == TexGen::kEyeLinear && projective_unit < 0) {
        projective_unit = units[k];
        coordinate_units[coordinate_count++] = kRqPair;
      }
    }
    coordinate_plane[k] = first + 2 * pair;
  }
  plane_count = first + 2 * coordinate_count;
}

void setup_triangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, const SetupTarget& target,
                    const AttributeLayout& layout, SetupOutput& out) {
  const unsigned crossing = v0.clip_codes | v1.clip_codes | v2.clip_codes;
  if (crossing & kNotFinite) return;
  // Trivially outside one side of the view volume: nothing to draw.
  if (v0.clip_codes & v1.clip_codes & v2.clip_codes) return;
  if (crossing == 0) {
    const WindowVertex* w[3] = {&v0.window, &v1.window, &v2.window};
    emit_window(w, target, layout, out);
    return;
  }

  // Sutherland–Hodgman against the crossed planes only, as draw_pipe_clip.c does it: each intersection is
  // interpolated from the outside vertex towards the inside one (so two triangles sharing a clipped edge get
  // bit-identical new vertices), and the polygon is fanned as (i−1, i, 0).
  ClipVertex buffers[2][3 + kPlaneCount];
  int count = 3;
  buffers[0][0] = v0;
  buffers[0][1] = v1;
  buffers[0][2] = v2;
  int current = 0;
  for (unsigned plane = 0; plane < kPlaneCount && count >= 3; ++plane) {
    if (!(crossing & (1u << plane))) continue;
    const ClipVertex* in = buffers[current];
    ClipVertex* clipped = buffers[1 - current];
    int out_count = 0;
    for (int i = 0; i < count; ++i) {
      const ClipVertex& a = in[i];
      const ClipVertex& b = in[(i + 1) % count];
      float da = distance(a.clip, plane, target), db = distance(b.clip, plane, target);
      bool a_in = da >= 0.0f, b_in = db >= 0.0f;
      if (a_in) clipped[out_count++] = a;
      if (a_in != b_in) clipped[out_count++] = a_in ? lerp(b, a, db / (db - da)) : lerp(a, b, da / (da - db));
    }
    count = out_count;
    current = 1 - current;
  }
  const ClipVertex* polygon = buffers[current];
  for (int i = 2; i < count; ++i) {
    const ClipVertex* v[3] = {&polygon[i - 1], &polygon[i], &polygon[0]};
    emit_clipped(v, target, layout, out);
  }
}

}  // namespace urushi
