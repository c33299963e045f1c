// Coverage: which pixels of a tile a triangle covers, with setup's integer edge functions (setup.h), and the
// depth test. Two walks share the tie rule. The deferred pass's first phase (cover() in coverage.cpp, selected
// per depth state and instruction set by select_cover) tests the edges a vector of pixels at a time and leaves
// per pixel the id of the triangle whose fragment last passed the depth test; row_spans finds each row's exact
// span for the blended Gouraud rows (blend.h), whose triangles are long and thin.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "core/raster/framebuffer.h"
#include "core/raster/setup.h"
#include "core/raster/state.h"

namespace urushi::raster {

inline bool depth_passes(DepthFunc func, float z, float stored) {
  switch (func) {
    case DepthFunc::kLess:
      return z < stored;
    case DepthFunc::kLequal:
      return z <= stored;
    case DepthFunc::kAlways:
      return true;
  }
  return true;
}

inline float clamp_depth(float z) {
  return z > 0.0f ? (z < 1.0f ? z : 1.0f) : 0.0f;
}  // NaN → 0

// Window z at pixel (x, y), in this association so that a row can hoist a0 + ay·y.
inline float depth_at(const Plane& z, int x, int y) {
  return clamp_depth((z.a0 + z.ay * static_cast<float>(y)) + z.ax * static_cast<float>(x));
}

// One pixel of the deferred first pass: the depth test, then the triangle id of the fragment that passed.
// Specialised per depth state, so the inner loop carries no state.
template <DepthFunc func, bool test, bool write>
inline void cover_pixel(float z, float& depth, std::uint32_t& id_slot, std::uint32_t id) {
  if (test && !depth_passes(func, z, depth)) return;
  if (write) depth = z;
  id_slot = id;
}

// The exact span of covered pixels in each row of a small triangle (32-bit edges, see TriangleCoverage), walked
// from row to row in integers — for long, thin triangles (add_gouraud_rows, blend_gouraud); for the bowl's small
// ones, testing the edges a vector of pixels at a time (cover) costs less than the divisions that start the walk.
// Pixel i = x − x0 is inside edge e when K_e + a_e·i ≥ 0, K_e the edge's value at (x0, y): an edge with a_e > 0
// bounds the span on the left at ⌈−K_e/a_e⌉, one with a_e < 0 on the right at ⌊K_e/−a_e⌋, and each bound moves
// by a quotient and a remainder per row (Bresenham's way), since K_e grows by b_e = |a_e|·q + r, 0 ≤ r < |a_e|.
// The a_e of a closed triangle sum to zero, so it has two edges on one side and one on the other, or one on each
// side and a horizontal edge (a_e = 0), which puts whole rows in or out. The row loop is specialised on those
// counts, so that it walks only real edges and keeps them in registers.
namespace row_spans {

struct Walk {
  std::int32_t bound, rest, step, carry, a;  // rest ∈ [0, a): the remainder of the division
};

inline std::int32_t floor_div(std::int32_t n, std::int32_t d) {
  return n >= 0 ? n / d : -((-n + d - 1) / d);
}

// One row down, without a branch on the remainder's carry (which is taken at random).
template <int direction>
inline void walk(Walk& w) {
  w.rest += w.carry;
  const std::int32_t over = -static_cast<std::int32_t>(w.rest >= w.a);  // 0 or −1
  w.rest -= w.a & over;
  w.bound += direction * (w.step - over);
}

struct Edges {
  Walk left[2], right[2];
  int lefts = 0, rights = 0;
  std::int32_t level = 0, level_step = 0;  // K and b of the horizontal edge, if any
};

template <int L, int R, typename Visit>
inline std::size_t rows(const Edges& edges, int width, int y0, int y1, Visit& visit) {
  Walk left[L], right[R];
  for (int k = 0; k < L; ++k) left[k] = edges.left[k];
  for (int k = 0; k < R; ++k) right[k] = edges.right[k];
  std::int32_t level = edges.level;
  const std::int32_t level_step = edges.level_step;
  std::size_t covered = 0;
  for (int y = y0; y <= y1; ++y) {
    int i0 = std::max(0, left[0].bound), i1 = std::min(width, right[0].bound);
    if constexpr (L == 2) i0 = std::max(i0, left[1].bound);
    if constexpr (R == 2) i1 = std::min(i1, right[1].bound);
    if ((L + R == 2 ? level >= 0 : true) && i0 <= i1) {
      visit(y, i0, i1);
      covered += static_cast<std::size_t>(i1 - i0 + 1);
    }
    for (int k = 0; k < L; ++k) walk<-1>(left[k]);
    for (int k = 0; k < R; ++k) walk<1>(right[k]);
    if constexpr (L + R == 2) level += level_step;
  }
  return covered;
}

// Calls visit(y, i0, i1) for each row y in [y0, y1] that the triangle covers, with its span [x0 + i0, x0 + i1]
// clipped to [x0, x1]; returns the pixels covered.
template <typename Visit>
std::size_t for_each(const TriangleCoverage& tri, int x0, int y0, int x1, int y1, Visit&& visit) {
  Edges edges;
  const int dx = x0 - tri.x0, dy = y0 - tri.y0;
  for (int e = 0; e < 3; ++e) {
    const std::int32_t k = tri.k0[e] + tri.a[e] * dx + tri.b[e] * dy;  // inside the bounding box: |K| < 2^30
    const std::int32_t a = tri.a[e], b = tri.b[e];
    if (a > 0 && edges.lefts < 2) {
      const std::int32_t q = floor_div(k, a), qb = floor_div(b, a);
      edges.left[edges.lefts++] = {-q, k - a * q, qb, b - a * qb, a};
    } else if (a < 0 && edges.rights < 2) {
      const std::int32_t q = floor_div(k, -a), qb = floor_div(b, -a);
      edges.right[edges.rights++] = {q, k + a * q, qb, b + a * qb, -a};
    } else {
      edges.level = k;
      edges.level_step = b;
    }
  }
  const int width = x1 - x0;
  if (edges.lefts == 2) return rows<2, 1>(edges, width, y0, y1, visit);
  if (edges.rights == 2) return rows<1, 2>(edges, width, y0, y1, visit);
  if (edges.lefts == 1 && edges.rights == 1) return rows<1, 1>(edges, width, y0, y1, visit);
  return 0;  // degenerate: setup culls triangles of zero area
}

}  // namespace row_spans

// The first pass of deferred shading for one triangle, clipped to [x0, x1] × [y0, y1] inside a tile whose last
// column is tile_x1: see cover() in coverage.cpp. `c` holds the 64-bit edge constants of a large triangle.
using CoverFn = void (*)(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1,
                         int tile_x1, Framebuffer& fb, std::uint32_t* ids, std::uint32_t id);

// The coverage pass for the draw's depth state, compiled for the dispatched target (core/base/simd_targets.h).
CoverFn select_cover(const DrawState& state);

// 4× multisampling (docs/fixed_function.md §17): llvmpipe's lp_sample_pos_4x, (0.375, 0.125), (0.875, 0.375),
// (0.125, 0.625), (0.625, 0.875) from the pixel's corner in its rasterizer's y, which for a framebuffer object is
// GL's (row 0 at the bottom): here from the pixel's centre, in 1/256 pixel.
inline constexpr int kSampleOffsets[Framebuffer::kMaxSamples][2] = {{-32, -96}, {96, -32}, {-96, 32}, {32, 96}};

// `tri` as seen by sample s: K (or the 64-bit constants, into `shifted`, for a large triangle) and the depth
// plane moved by the sample's offset, so that pixel (x, y) of the result is the sample's point.
inline TriangleCoverage at_sample(const TriangleCoverage& tri, const std::int64_t* c, int s, std::int64_t shifted[3]) {
  const int ox = kSampleOffsets[s][0], oy = kSampleOffsets[s][1];
  TriangleCoverage out = tri;
  for (int e = 0; e < 3; ++e) {
    const std::int64_t move = std::int64_t{tri.a[e]} * ox + std::int64_t{tri.b[e]} * oy;
    if (tri.small())
      out.k0[e] = tri.k0[e] + static_cast<std::int32_t>((std::int64_t{tri.rem[e]} + move) >> kSubpixelBits);
    else
      shifted[e] = c[e] + move;
  }
  // The offsets are multiples of 1/256: exact in float.
  const float fx = static_cast<float>(ox) / kSubpixelOne, fy = static_cast<float>(oy) / kSubpixelOne;
  out.z.a0 = tri.z.a0 + (tri.z.ax * fx + tri.z.ay * fy);
  return out;
}

// The first pass of deferred shading for every sample of a multisampled `fb` at once: for sample s, what
// CoverFn does for at_sample(tri, c, s) into fb.sample_plane(s) and ids[s] (its slot of pixel (x0, y0)). One
// call per triangle instead of one per sample: the bowl's triangles cover a few pixels each, so the work per
// triangle and row, not per pixel, is most of the pass.
using CoverSamplesFn = void (*)(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1,
                                int tile_x1, Framebuffer& fb, std::uint32_t* const* ids, std::uint32_t id);
CoverSamplesFn select_cover_samples(const DrawState& state);

}  // namespace urushi::raster
