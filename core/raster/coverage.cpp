#include "core/raster/coverage.h"

#include <cstring>

#include "core/base/simd.h"
#include "core/raster/bins.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace urushi::raster {
namespace {

// Edges in int64, one pixel at a time: for triangles whose edge values do not fit 32 bits.
template <DepthFunc func, bool test, bool write>
void cover_large(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1,
                 Framebuffer& fb, std::uint32_t* ids, std::uint32_t id) {  // ids: the slot of pixel (x0, y0)
  const std::int64_t sx0 = std::int64_t{tri.a[0]} * kSubpixelOne, sx1 = std::int64_t{tri.a[1]} * kSubpixelOne,
                     sx2 = std::int64_t{tri.a[2]} * kSubpixelOne;
  const std::int64_t sy0 = std::int64_t{tri.b[0]} * kSubpixelOne, sy1 = std::int64_t{tri.b[1]} * kSubpixelOne,
                     sy2 = std::int64_t{tri.b[2]} * kSubpixelOne;
  std::int64_t r0 = c[0] + sx0 * x0 + sy0 * y0, r1 = c[1] + sx1 * x0 + sy1 * y0, r2 = c[2] + sx2 * x0 + sy2 * y0;
  for (int y = y0; y <= y1; ++y, r0 += sy0, r1 += sy1, r2 += sy2) {
    std::int64_t e0 = r0, e1 = r1, e2 = r2;
    float* depth = fb.depth_row(y) + x0;
    std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
    const float z_row = tri.z.a0 + tri.z.ay * static_cast<float>(y);
    for (int x = x0; x <= x1; ++x, e0 += sx0, e1 += sx1, e2 += sx2) {
      if ((e0 | e1 | e2) < 0) continue;
      cover_pixel<func, test, write>(clamp_depth(z_row + tri.z.ax * static_cast<float>(x)), depth[x - x0],
                                     id_row[x - x0], id);
    }
  }
}

// The first pass of deferred shading for one triangle in one tile: coverage and the depth test, leaving in
// `ids` (its slot for pixel (x0, y0); rows kTileSize apart) the triangle whose fragment
// last passed. Four pixels of a row at a time in 32-bit lanes (see TriangleCoverage); specialised per depth
// state, so that the inner loop carries no state. `tile_x1` bounds the vector stores: pixels right of the tile
// belong to another thread.
template <DepthFunc func, bool test, bool write>
void cover(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1, int tile_x1,
           Framebuffer& fb, std::uint32_t* ids, std::uint32_t id) {
  if (!tri.small()) return cover_large<func, test, write>(tri, c, x0, y0, x1, y1, fb, ids, id);
  using simd::f32x4;
  using simd::i32x4;
  const f32x4 lanef{0, 1, 2, 3};
  const int dx = x0 - tri.x0, dy = y0 - tri.y0;
  std::int32_t r0 = tri.k0[0] + tri.a[0] * dx + tri.b[0] * dy, r1 = tri.k0[1] + tri.a[1] * dx + tri.b[1] * dy,
               r2 = tri.k0[2] + tri.a[2] * dx + tri.b[2] * dy;
  // {0, a, 2a, 3a} by adds: SSE2 has no 32-bit lane multiply.
  auto steps = [](std::int32_t a) {
    const std::int32_t a2 = a + a;
    return i32x4{0, a, a2, a2 + a};
  };
  const i32x4 step0 = steps(tri.a[0]), step1 = steps(tri.a[1]), step2 = steps(tri.a[2]);
  const std::int32_t a4_0 = 4 * tri.a[0], a4_1 = 4 * tri.a[1], a4_2 = 4 * tri.a[2];
  const f32x4 zx = f32x4{} + tri.z.ax;
  for (int y = y0; y <= y1; ++y, r0 += tri.b[0], r1 += tri.b[1], r2 += tri.b[2]) {
    i32x4 e0 = r0 + step0, e1 = r1 + step1, e2 = r2 + step2;
    float* depth = fb.depth_row(y) + x0;
    std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
    const float z_row = tri.z.a0 + tri.z.ay * static_cast<float>(y);
    for (int x = x0, i = 0; x <= x1; x += 4, i += 4, e0 += a4_0, e1 += a4_1, e2 += a4_2) {
      // Lanes right of x1 need no mask inside the tile: there they lie outside the triangle's bounding box,
      // which holds every covered pixel, so the edge test already rejects them.
      i32x4 inside = (e0 | e1 | e2) >= 0;
      if (!simd::any(inside)) continue;
      const f32x4 z = simd::clamp(z_row + zx * (lanef + static_cast<float>(x)), 0.0f, 1.0f);
      if (x + 3 <= tile_x1) {
        f32x4 d;
        std::memcpy(&d, depth + i, sizeof d);
        i32x4 pass = inside;
        if constexpr (test) {
          if constexpr (func == DepthFunc::kLess) pass &= z < d;
          if constexpr (func == DepthFunc::kLequal) pass &= z <= d;
        }
        if constexpr (write) {
          d = pass ? z : d;
          std::memcpy(depth + i, &d, sizeof d);
        }
        i32x4 old;
        std::memcpy(&old, id_row + i, sizeof old);
        old = pass ? static_cast<std::int32_t>(id) : old;
        std::memcpy(id_row + i, &old, sizeof old);
      } else {
        for (int k = 0; k < 4 && x + k <= x1; ++k)
          if (inside[k]) cover_pixel<func, test, write>(z[k], depth[i + k], id_row[i + k], id);
      }
    }
  }
}

#if defined(__x86_64__)
// cover() eight pixels at a time, for x86-64 processors with AVX2 (chosen at run time, select_cover): the
// bowl's and the kiosk's triangles are a few pixels wide, so most rows take one step instead of two. Lane for
// lane the same integer edge tests and the same float depth arithmetic (AVX2 implies no FMA, so nothing is
// contracted): the same bits. A copy of cover() rather than one template for both widths: GCC will not inline
// the AVX2 intrinsic of the any-lane test into code compiled for the baseline, and the portable test (the two
// halves folded) costs 1.3 % more instructions per 1080p frame.
template <DepthFunc func, bool test, bool write>
[[gnu::target("avx2")]] void cover_avx2(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1,
                                        int y1, int tile_x1, Framebuffer& fb, std::uint32_t* ids, std::uint32_t id) {
  if (!tri.small()) return cover_large<func, test, write>(tri, c, x0, y0, x1, y1, fb, ids, id);
  using f32x8 = float __attribute__((vector_size(32)));
  using i32x8 = std::int32_t __attribute__((vector_size(32)));
  const f32x8 lanef{0, 1, 2, 3, 4, 5, 6, 7};
  const i32x8 lane{0, 1, 2, 3, 4, 5, 6, 7};
  const int dx = x0 - tri.x0, dy = y0 - tri.y0;
  std::int32_t r0 = tri.k0[0] + tri.a[0] * dx + tri.b[0] * dy, r1 = tri.k0[1] + tri.a[1] * dx + tri.b[1] * dy,
               r2 = tri.k0[2] + tri.a[2] * dx + tri.b[2] * dy;
  const i32x8 step0 = lane * tri.a[0], step1 = lane * tri.a[1], step2 = lane * tri.a[2];
  const std::int32_t a8_0 = 8 * tri.a[0], a8_1 = 8 * tri.a[1], a8_2 = 8 * tri.a[2];
  const f32x8 zx = f32x8{} + tri.z.ax, zero = f32x8{}, one = zero + 1.0f;
  for (int y = y0; y <= y1; ++y, r0 += tri.b[0], r1 += tri.b[1], r2 += tri.b[2]) {
    i32x8 e0 = r0 + step0, e1 = r1 + step1, e2 = r2 + step2;
    float* depth = fb.depth_row(y) + x0;
    std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
    const float z_row = tri.z.a0 + tri.z.ay * static_cast<float>(y);
    for (int x = x0, i = 0; x <= x1; x += 8, i += 8, e0 += a8_0, e1 += a8_1, e2 += a8_2) {
      // As in cover(): lanes right of x1 lie outside the bounding box, so the edge test rejects them.
      const i32x8 inside = (e0 | e1 | e2) >= 0;
      if (_mm256_testz_si256(reinterpret_cast<__m256i>(inside), reinterpret_cast<__m256i>(inside))) continue;
      f32x8 z = z_row + zx * (lanef + static_cast<float>(x));
      z = z > zero ? z : zero;  // simd::clamp's order: NaN becomes 0
      z = z < one ? z : one;
      if (x + 7 <= tile_x1) {
        f32x8 d;
        std::memcpy(&d, depth + i, sizeof d);
        i32x8 pass = inside;
        if constexpr (test) {
          if constexpr (func == DepthFunc::kLess) pass &= z < d;
          if constexpr (func == DepthFunc::kLequal) pass &= z <= d;
        }
        if constexpr (write) {
          d = pass ? z : d;
          std::memcpy(depth + i, &d, sizeof d);
        }
        i32x8 old;
        std::memcpy(&old, id_row + i, sizeof old);
        old = pass ? static_cast<std::int32_t>(id) : old;
        std::memcpy(id_row + i, &old, sizeof old);
      } else {
        for (int k = 0; k < 8 && x + k <= x1; ++k)
          if (inside[k]) cover_pixel<func, test, write>(z[k], depth[i + k], id_row[i + k], id);
      }
    }
  }
}
#endif

template <DepthFunc func>
CoverFn select_cover(bool test, bool write, bool avx2) {
#if defined(__x86_64__)
  if (avx2) {
    if (!test) return &cover_avx2<func, false, false>;
    return write ? &cover_avx2<func, true, true> : &cover_avx2<func, true, false>;
  }
#else
  (void)avx2;
#endif
  if (!test) return &cover<func, false, false>;
  return write ? &cover<func, true, true> : &cover<func, true, false>;
}

}  // namespace

CoverFn select_cover(const DrawState& s, bool avx2) {
  switch (s.depth_func) {
    case DepthFunc::kLess: return select_cover<DepthFunc::kLess>(s.depth_test, s.depth_write, avx2);
    case DepthFunc::kLequal: return select_cover<DepthFunc::kLequal>(s.depth_test, s.depth_write, avx2);
    case DepthFunc::kAlways: return select_cover<DepthFunc::kAlways>(s.depth_test, s.depth_write, avx2);
  }
  return nullptr;
}

}  // namespace urushi::raster
