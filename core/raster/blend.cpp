#include "core/raster/blend.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include "core/base/simd.h"
#include "core/raster/bins.h"
#include "core/raster/coverage.h"

namespace urushi::raster {

using simd::f32x4;

void write_pixel(Framebuffer& fb, Blend blend, int x, int y, const float c[4]) {
  if (fb.format() == Framebuffer::Format::kRgba8) {
    std::uint32_t& dst = fb.colour8_row(y)[x];
    if (blend == Blend::kOff) {
      dst = pack8(c);
      return;
    }
    if (blend == Blend::kAdditive) {
      // Saturating add of the two 8-bit values, as the unorm8 blend unit computes it.
      std::uint32_t out = 0;
      for (int i = 0; i < 4; ++i)
        out |= std::min(255u, std::uint32_t{float_to_unorm8(c[i])} + ((dst >> (8 * i)) & 255u)) << (8 * i);
      dst = out;
      return;
    }
    const float a = c[3] > 0.0f ? (c[3] < 1.0f ? c[3] : 1.0f) : 0.0f;
    float r[4];
    for (int i = 0; i < 4; ++i) {
      const float s = c[i] > 0.0f ? (c[i] < 1.0f ? c[i] : 1.0f) : 0.0f;
      r[i] = s * a + static_cast<float>((dst >> (8 * i)) & 255u) / 255.0f * (1.0f - a);
    }
    dst = pack8(r);
  } else {
    RgbaF& dst = fb.colourf_row(y)[x];
    if (blend == Blend::kOff) {
      dst = {c[0], c[1], c[2], c[3]};
    } else if (blend == Blend::kAdditive) {
      dst = {dst.r + c[0], dst.g + c[1], dst.b + c[2], dst.a + c[3]};
    } else {
      float a = c[3];
      dst = {c[0] * a + dst.r * (1 - a), c[1] * a + dst.g * (1 - a), c[2] * a + dst.b * (1 - a),
             c[3] * a + dst.a * (1 - a)};
    }
  }
}

namespace {

// blend_gouraud's common case, the sphere-map meshes: orthographic (1/w ≡ 1), additive into a float target,
// no depth. Their triangles are long and thin — a row crosses two or three pixels — so instead of four pixels
// per vector (mostly empty lanes), each line's exact span is found once and every pixel in it is one vector
// of its four channels: (a0 + ax·fx) + ay·fy per channel, blend_gouraud's arithmetic, same bits. Both terms
// depend on one coordinate each: the one along the lines is tabulated once per triangle and tile, the other
// found once per line, and a pixel costs two adds. A triangle taller than it is wide is walked column by
// column (row_spans on the transposed edges: the same pixels, by the same integer tie rule), which walks
// fewer lines: the lobe meshes' slivers run along rings around the highlight, upright beside it.
std::size_t add_gouraud_rows(const TriangleCoverage& tri, TriangleAttributes attr, int x0, int y0, int x1, int y1,
                             Framebuffer& fb) {
  f32x4 a0, ax, ay;
  for (int c = 0; c < 4; ++c) {
    const Plane p = attr.plane(1 + c);
    a0[c] = p.a0;
    ax[c] = p.ax;
    ay[c] = p.ay;
  }
  const float vx = attr.x0(), vy = attr.y0();
  auto column_term = [&](int x) { return a0 + ax * (static_cast<float>(x) + 0.5f - vx); };
  auto row_term = [&](int y) { return ay * (static_cast<float>(y) + 0.5f - vy); };
  RgbaF* const pixels = fb.colourf_row(0);
  const std::size_t stride = static_cast<std::size_t>(fb.width());
  auto add = [](RgbaF* pixel, const f32x4& value) {
    f32x4 d;
    std::memcpy(&d, &pixel->r, sizeof d);  // 4 floats
    d += value;
    std::memcpy(&pixel->r, &d, sizeof d);
  };
  f32x4 inner[kTileSize];  // the term of the coordinate along the lines, at x0 + i (or y0 + j)
  if (y1 - y0 <= x1 - x0) {
    for (int i = 0; i <= x1 - x0; ++i) inner[i] = column_term(x0 + i);
    return row_spans::for_each(tri, x0, y0, x1, y1, [&](int y, int i0, int i1) {
      const f32x4 term = row_term(y);
      RgbaF* row = pixels + static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x0);
      for (int i = i0; i <= i1; ++i) add(row + i, inner[i] + term);
    });
  }
  for (int j = 0; j <= y1 - y0; ++j) inner[j] = row_term(y0 + j);
  TriangleCoverage transposed = tri;
  for (int e = 0; e < 3; ++e) std::swap(transposed.a[e], transposed.b[e]);
  std::swap(transposed.x0, transposed.y0);
  std::swap(transposed.x1, transposed.y1);
  return row_spans::for_each(transposed, y0, x0, y1, x1, [&](int x, int j0, int j1) {
    const f32x4 term = column_term(x);
    RgbaF* column = pixels + static_cast<std::size_t>(y0) * stride + static_cast<std::size_t>(x);
    for (int j = j0; j <= j1; ++j) add(column + static_cast<std::size_t>(j) * stride, term + inner[j]);
  });
}

}  // namespace

// Blended fragments of an untextured triangle (Gouraud colour only, like the sphere-map meshes of §3.3, which
// add light by light). Without textures nothing needs a 2×2 quad, so each row's exact span (row_spans) is shaded
// four pixels at a time; colours are exactly those of shade_quad (the same plane arithmetic per pixel), blended
// pixel by pixel in submission order. Small triangles only (32-bit edges); returns the fragments shaded.
std::size_t blend_gouraud(const DrawState& state, const TriangleCoverage& tri, TriangleAttributes attr, int x0, int y0,
                          int x1, int y1, Framebuffer& fb) {
  {
    const Plane p0 = attr.plane(0);
    if (fb.format() == Framebuffer::Format::kRgbaF && state.blend == Blend::kAdditive && !state.depth_test &&
        p0.a0 == 1.0f && p0.ax == 0.0f && p0.ay == 0.0f)
      return add_gouraud_rows(tri, attr, x0, y0, x1, y1, fb);
  }
  using simd::i32x4;
  const i32x4 lane{0, 1, 2, 3};
  const f32x4 lanef{0, 1, 2, 3};
  const bool test = state.depth_test, write_depth = state.depth_test && state.depth_write;
  const bool float_target = fb.format() == Framebuffer::Format::kRgbaF;
  const bool additive_float = float_target && state.blend == Blend::kAdditive && !test && !write_depth;
  const Plane p0 = attr.plane(0), pr = attr.plane(1), pg = attr.plane(2), pb = attr.plane(3), pa = attr.plane(4);
  const bool affine = p0.a0 == 1.0f && p0.ax == 0.0f && p0.ay == 0.0f;
  std::size_t shaded = 0;
  row_spans::for_each(tri, x0, y0, x1, y1, [&](int y, int i0, int i1) {
    const i32x4 from = i32x4{} + (x0 + i0), to = i32x4{} + (x0 + i1);
    const f32x4 fy = (f32x4{} + static_cast<float>(y)) + 0.5f - attr.y0();
    for (int x = (x0 + i0) & ~3; x <= x0 + i1; x += 4) {
      // Groups start at multiples of 4, inside the tile (its left edge is one); lanes off the span stay out.
      const i32x4 inside = ((lane + x) >= from) & ((lane + x) <= to);
      const f32x4 fx = (lanef + static_cast<float>(x)) + 0.5f - attr.x0();
      auto linear = [&](const Plane& p) { return p.a0 + p.ax * fx + p.ay * fy; };
      // Orthographic draws (the sphere maps) have 1/w ≡ 1, and x · (1/1) is x: skip the divide, same bits.
      const f32x4 w = affine ? f32x4{} + 1.0f : 1.0f / linear(p0);
      const f32x4 r = affine ? linear(pr) : linear(pr) * w, g = affine ? linear(pg) : linear(pg) * w,
                  b = affine ? linear(pb) : linear(pb) * w, a = affine ? linear(pa) : linear(pa) * w;
      if (additive_float && x + 3 <= x1) {
        // Whole groups of the float target at once: lanes outside the triangle add zero, which leaves any
        // value as it was (the pixels belong to this tile, so to this thread).
        f32x4 px[4] = {r, g, b, a};
        simd::transpose4(px[0], px[1], px[2], px[3]);  // channel vectors → one RGBA vector per pixel
        float* dst = &fb.colourf_row(y)[x].r;          // RgbaF is four packed floats
        for (int k = 0; k < 4; ++k) {
          f32x4 d;
          std::memcpy(&d, dst + 4 * k, sizeof d);
          d += reinterpret_cast<f32x4>(reinterpret_cast<i32x4>(px[k]) & (i32x4{} + inside[k]));
          std::memcpy(dst + 4 * k, &d, sizeof d);
        }
        shaded += static_cast<std::size_t>(-(inside[0] + inside[1] + inside[2] + inside[3]));  // lanes are 0 or −1
        continue;
      }
      for (int k = 0; k < 4; ++k) {
        if (!inside[k]) continue;
        const int px = x + k;
        if (test || write_depth) {
          const float z = depth_at(tri.z, px, y);
          float& stored = fb.depth_row(y)[px];
          if (test && !depth_passes(state.depth_func, z, stored)) continue;
          if (write_depth) stored = z;
        }
        if (float_target && state.blend == Blend::kAdditive) {
          RgbaF& dst = fb.colourf_row(y)[px];
          dst = {dst.r + r[k], dst.g + g[k], dst.b + b[k], dst.a + a[k]};
        } else {
          const float c[4] = {r[k], g[k], b[k], a[k]};
          write_pixel(fb, state.blend, px, y, c);
        }
        ++shaded;
      }
    }
  });
  return shaded;
}

}  // namespace urushi::raster
