#include "core/raster/setup.h"

#include <algorithm>
#include <cmath>

namespace urushi {
namespace {

// The view volume's planes in the order llvmpipe's draw module clips against them (draw_pipe_clip.c).
enum ClipPlane : unsigned { kRight, kLeft, kTop, kBottom, kNear, kFar, kPlaneCount };

// Signed distance of a clip-space point to a plane: negative outside.
float distance(const glm::vec4& c, unsigned plane) {
  switch (plane) {
    case kRight: return c.w - c.x;
    case kLeft: return c.x + c.w;
    case kTop: return c.w - c.y;
    case kBottom: return c.y + c.w;
    case kNear: return c.z + c.w;
    default: return c.w - c.z;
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
  return v;
}

std::int32_t snap(float window) {
  return static_cast<std::int32_t>(std::lrint((window - 0.5f) * static_cast<float>(kSubpixelOne)));
}

// ⌊a/256⌋ and ⌈a/256⌉ (C++20's >> on a negative value is an arithmetic shift, which floors).
std::int32_t floor_pixel(std::int32_t a) { return a >> kSubpixelBits; }
std::int32_t ceil_pixel(std::int32_t a) { return -((-a) >> kSubpixelBits); }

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

// `projected`: the vertices' window coordinates are set (they came straight from the vertex stage).
void emit(const ClipVertex* v[3], bool projected, const SetupTarget& target, const AttributeLayout& layout,
          SetupOutput& out) {
  WindowVertex w[3];
  for (int i = 0; i < 3; ++i)
    w[i] = projected ? v[i]->window : to_window(v[i]->clip, target.width, target.height);
  std::int64_t area = std::int64_t{w[1].fx - w[0].fx} * (w[2].fy - w[0].fy) -
                      std::int64_t{w[2].fx - w[0].fx} * (w[1].fy - w[0].fy);
  if (area == 0) return;
  bool ccw = area > 0;
  if ((ccw && target.cull_ccw) || (!ccw && target.cull_cw)) return;

  std::int32_t min_x = std::min({w[0].fx, w[1].fx, w[2].fx}), max_x = std::max({w[0].fx, w[1].fx, w[2].fx});
  std::int32_t min_y = std::min({w[0].fy, w[1].fy, w[2].fy}), max_y = std::max({w[0].fy, w[1].fy, w[2].fy});
  const std::int32_t x0 = std::max(0, ceil_pixel(min_x));
  const std::int32_t y0 = std::max(0, ceil_pixel(min_y));
  const std::int32_t x1 = std::min(target.width - 1, floor_pixel(max_x));
  const std::int32_t y1 = std::min(target.height - 1, floor_pixel(max_y));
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
    const WindowVertex& a = w[order[e]];
    const WindowVertex& b = w[order[(e + 1) % 3]];
    std::int32_t ea = a.fy - b.fy, eb = b.fx - a.fx;
    std::int64_t c = -(std::int64_t{ea} * a.fx + std::int64_t{eb} * a.fy);
    bool inclusive = ea > 0 || (ea == 0 && eb > 0);
    tri.a[e] = ea;
    tri.b[e] = eb;
    edge_c[e] = inclusive ? c : c - 1;
  }
  // Under 1024 pixels on each side, |a|, |b| < 2^18 and every K over the bounding box (and the three pixels a
  // vector may overshoot it by) is below (|a| + |b|)·1027 < 2^30.
  constexpr std::int32_t kSmallExtent = 1024 * kSubpixelOne;
  const bool small = max_x - min_x < kSmallExtent && max_y - min_y < kSmallExtent;
  for (int e = 0; e < 3; ++e) {
    tri.k0[e] = small ? static_cast<std::int32_t>((edge_c[e] >> kSubpixelBits) + std::int64_t{tri.a[e]} * x0 +
                                                  std::int64_t{tri.b[e]} * y0)
                      : 0;
  }
  tri.large = small ? kSmall : out.keep_edge_constants(edge_c);

  attr[0] = w[0].x;
  attr[1] = w[0].y;
  float dx1 = w[1].x - w[0].x, dy1 = w[1].y - w[0].y, dx2 = w[2].x - w[0].x, dy2 = w[2].y - w[0].y;
  float det = dx1 * dy2 - dx2 * dy1;
  float inv_det = det != 0.0f ? 1.0f / det : 0.0f;
  auto plane = [&](float f0, float f1, float f2) {
    float d1 = f1 - f0, d2 = f2 - f0;
    return Plane{f0, (d1 * dy2 - d2 * dy1) * inv_det, (d2 * dx1 - d1 * dx2) * inv_det};
  };
  float* next = attr + 2;
  auto store = [&](const Plane& p) {
    next[0] = p.a0;
    next[1] = p.ax;
    next[2] = p.ay;
    next += 3;
  };
  tri.z = plane(w[0].z, w[1].z, w[2].z);
  tri.z.a0 -= tri.z.ax * (w[0].x - 0.5f) + tri.z.ay * (w[0].y - 0.5f);  // depth planes start at pixel (0, 0)
  store(plane(w[0].oow, w[1].oow, w[2].oow));
  if (layout.colour) {
    for (int c = 0; c < 4; ++c)
      store(plane(v[0]->colour[c] * w[0].oow, v[1]->colour[c] * w[1].oow, v[2]->colour[c] * w[2].oow));
  }
  for (int k = 0; k < layout.unit_count; ++k) {
    int u = layout.units[k];
    for (int c = 0; c < 2; ++c)
      store(plane(v[0]->tex[u][c] * w[0].oow, v[1]->tex[u][c] * w[1].oow, v[2]->tex[u][c] * w[2].oow));
  }
}

}  // namespace

unsigned clip_codes(const glm::vec4& clip) {
  if (!finite(clip)) return kNotFinite;
  unsigned code = 0;
  for (unsigned p = 0; p < kPlaneCount; ++p)
    if (distance(clip, p) < 0.0f) code |= 1u << p;
  return code;
}

void project_vertex(ClipVertex& v, int width, int height) {
  v.clip_codes = clip_codes(v.clip);
  if (v.clip_codes == 0) v.window = to_window(v.clip, width, height);
}

AttributeLayout::AttributeLayout(const DrawState& state) : colour(false), units{}, unit_count(0) {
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
  plane_count = 1 + (colour ? 4 : 0) + 2 * unit_count;
}

void setup_triangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, const SetupTarget& target,
                    const AttributeLayout& layout, SetupOutput& out) {
  const unsigned crossing = v0.clip_codes | v1.clip_codes | v2.clip_codes;
  if (crossing & kNotFinite) return;
  // Trivially outside one side of the view volume: nothing to draw.
  if (v0.clip_codes & v1.clip_codes & v2.clip_codes) return;
  if (crossing == 0) {
    const ClipVertex* v[3] = {&v0, &v1, &v2};
    emit(v, true, target, layout, out);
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
      float da = distance(a.clip, plane), db = distance(b.clip, plane);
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
    emit(v, false, target, layout, out);
  }
}

}  // namespace urushi
