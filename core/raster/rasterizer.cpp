#include "core/raster/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/image/colour.h"
#include "core/raster/sampler.h"
#include "core/raster/setup.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace urushi {
namespace {

constexpr std::size_t kChunkTriangles = 1024;  // setup work item; at most 7 clipped triangles each fit a uint16
constexpr std::size_t kVertexBatch = 4096;
constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;
constexpr std::uint32_t kPrefetchAhead = 6;

// Starts loading `lines` cache lines from `address` (a hint; no effect on results).
inline void prefetch(const void* address, int lines) {
  for (int i = 0; i < lines; ++i) __builtin_prefetch(static_cast<const char*>(address) + 64 * i);
}

// The triangles one chunk of the index buffer set up, and their bins: the triangles touching tile t are
// entries[offsets[t] .. offsets[t+1]), in submission order.
// Aligned to keep chunks that different threads fill off each other's cache lines: appending a triangle writes
// the chunk's counters.
struct alignas(128) Chunk {
  SetupOutput triangles;
  std::vector<std::uint32_t> offsets;
  std::vector<std::uint16_t> entries;
};

struct UnitProgram {
  const Texture* texture;
  sampling::SampleQuadFn sample;
  sampling::SampleQuad8Fn sample8;  // RGBA8 textures only
  sampling::SamplePairFn sample_pair;  // samples this unit and the next one together, when set
  TexEnv env;
  int plane;  // of s/w; t/w follows
};

inline bool depth_passes(DepthFunc func, float z, float stored) {
  switch (func) {
    case DepthFunc::kLess: return z < stored;
    case DepthFunc::kLequal: return z <= stored;
    case DepthFunc::kAlways: return true;
  }
  return true;
}

inline float clamp_depth(float z) { return z > 0.0f ? (z < 1.0f ? z : 1.0f) : 0.0f; }  // NaN → 0

// Window z at pixel (x, y), in this association so that a row can hoist a0 + ay·y.
inline float depth_at(const Plane& z, int x, int y) {
  return clamp_depth((z.a0 + z.ay * static_cast<float>(y)) + z.ax * static_cast<float>(x));
}

// The first pass of deferred shading for one triangle in one tile: coverage and the depth test, leaving in
// `ids` (its slot for pixel (x0, y0); rows kTileSize apart) the triangle whose fragment
// last passed. Specialised per depth state, so the inner loop carries no state.
template <DepthFunc func, bool test, bool write>
inline void cover_pixel(float z, float& depth, std::uint32_t& id_slot, std::uint32_t id) {
  if (test && !depth_passes(func, z, depth)) return;
  if (write) depth = z;
  id_slot = id;
}

// The exact span of covered pixels in each row of a small triangle (32-bit edges, see TriangleCoverage), walked
// from row to row in integers — for long, thin triangles (add_gouraud_rows, blend_gouraud); for the bowl's small
// ones, testing the edges four pixels at a time (cover) costs less than the divisions that start the walk.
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

inline std::int32_t floor_div(std::int32_t n, std::int32_t d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }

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

using CoverFn = void (*)(const TriangleCoverage&, const std::int64_t*, int, int, int, int, int, Framebuffer&,
                         std::uint32_t*, std::uint32_t);

std::atomic<bool> wide_vectors_allowed{true};

#if defined(__x86_64__)
// Whether this draw takes the AVX2 copies: the processor has AVX2 and wide vectors are allowed.
bool use_avx2() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 && wide_vectors_allowed.load(std::memory_order_relaxed);
}
#endif

template <DepthFunc func>
CoverFn select_cover(bool test, bool write) {
#if defined(__x86_64__)
  if (use_avx2()) {
    if (!test) return &cover_avx2<func, false, false>;
    return write ? &cover_avx2<func, true, true> : &cover_avx2<func, true, false>;
  }
#endif
  if (!test) return &cover<func, false, false>;
  return write ? &cover<func, true, true> : &cover<func, true, false>;
}

CoverFn select_cover(const DrawState& s) {
  switch (s.depth_func) {
    case DepthFunc::kLess: return select_cover<DepthFunc::kLess>(s.depth_test, s.depth_write);
    case DepthFunc::kLequal: return select_cover<DepthFunc::kLequal>(s.depth_test, s.depth_write);
    case DepthFunc::kAlways: return select_cover<DepthFunc::kAlways>(s.depth_test, s.depth_write);
  }
  return nullptr;
}

struct FragmentProgram;
using ShadeVisibleFn = std::size_t (*)(const FragmentProgram& program, const Chunk* chunks, const std::uint32_t* ids,
                                       int tx0, int ty0, int dirty_x0, int dirty_y0, int dirty_x1, int dirty_y1,
                                       Framebuffer& fb);
std::size_t shade_visible(const FragmentProgram&, const Chunk*, const std::uint32_t*, int, int, int, int, int, int,
                          Framebuffer&);
#if defined(__x86_64__)
std::size_t shade_visible_avx2(const FragmentProgram&, const Chunk*, const std::uint32_t*, int, int, int, int, int,
                               int, Framebuffer&);
#endif

// Everything the fragment stage needs, resolved once per draw.
struct FragmentProgram {
  FragmentProgram(const DrawState& state, Framebuffer::Format target)
      : layout(state), cover(select_cover(state)), clamp_fragments(target == Framebuffer::Format::kRgba8) {
    bool taken = false;  // the previous unit is sampled with the one before it
    const bool wide = wide_vectors_allowed.load(std::memory_order_relaxed);
    for (int k = 0; k < layout.unit_count; ++k) {
      const TextureUnit& unit = state.units[static_cast<std::size_t>(layout.units[k])];
      units[k] = {unit.texture,
                  sampling::select_sampler(*unit.texture, unit.filter, unit.wrap_s, unit.wrap_t, wide),
                  sampling::select_sampler8(*unit.texture, unit.filter, unit.wrap_s, unit.wrap_t, wide),
                  nullptr,
                  unit.env,
                  layout.coordinate_plane[k]};
      // Two units reading the same coordinates with the same addressing find the same texels and weights:
      // sample them together (the kiosk's metal and coat sphere maps).
      const bool pairs = k > 0 && !taken && units[k - 1].plane == units[k].plane;
      taken = false;
      if (pairs) {
        const TextureUnit& previous = state.units[static_cast<std::size_t>(layout.units[k - 1])];
        if (previous.filter == unit.filter && previous.wrap_s == unit.wrap_s && previous.wrap_t == unit.wrap_t)
          units[k - 1].sample_pair = sampling::select_pair_sampler(
              *previous.texture, *unit.texture, unit.filter, unit.wrap_s, unit.wrap_t, wide);
        taken = units[k - 1].sample_pair != nullptr;
      }
    }
#if defined(__x86_64__)
    if (use_avx2()) shade_visible = &shade_visible_avx2;
#endif
    // The makie pass without lighting — REPLACE of the residual texture, then INTERPOLATE with the sphere map —
    // needs no float colour at all: in 8 bits it is exactly (T·a + P·(255−a) + 127) div 255 (FIXED_FUNCTION.md).
    eight_bit = target == Framebuffer::Format::kRgba8 && !layout.colour && layout.unit_count >= 1 &&
                layout.unit_count <= 2 && units[0].env == TexEnv::kReplace && units[0].sample8 &&
                (layout.unit_count == 1 || (units[1].env == TexEnv::kCombineInterpolate && units[1].sample8));
  }
  AttributeLayout layout;
  CoverFn cover;
  UnitProgram units[kMaxTextureUnits]{};
  bool eight_bit = false;  // shade_quad8 computes this draw's colours exactly
  bool clamp_fragments;    // the texture environment clamps (FIXED_ONLY: 8-bit targets)
  bool gouraud_only = layout.unit_count == 0;  // no texture: colours need no quads (blend_gouraud)
  ShadeVisibleFn shade_visible = &urushi::shade_visible;  // the deferred pass (raster_tile's phase 2)
};

using simd::f32x4;

// A quad's colours, channel by channel, one lane per pixel.
struct QuadColour {
  f32x4 r, g, b, a;
};

// `clamp`: GL_CLAMP_FRAGMENT_COLOR's default, FIXED_ONLY (ARB_color_buffer_float), clamps the texture
// environment's results for 8-bit targets only; into a float target ADD's highlights keep their radiance.
[[gnu::always_inline]] inline void apply_env(TexEnv env, const sampling::QuadTexels& t, QuadColour& p, bool clamp) {
  const f32x4 one = f32x4{} + 1.0f;
  switch (env) {
    case TexEnv::kReplace:
      p = {t.r, t.g, t.b, t.a};
      break;
    case TexEnv::kModulate:
      p = {p.r * t.r, p.g * t.g, p.b * t.b, p.a * t.a};
      break;
    case TexEnv::kDecal:
      p.r = p.r * (one - t.a) + t.r * t.a;
      p.g = p.g * (one - t.a) + t.g * t.a;
      p.b = p.b * (one - t.a) + t.b * t.a;
      break;
    case TexEnv::kAdd:
      p.r += t.r;
      p.g += t.g;
      p.b += t.b;
      if (clamp) {
        p.r = simd::clamp(p.r, -1e30f, 1.0f);
        p.g = simd::clamp(p.g, -1e30f, 1.0f);
        p.b = simd::clamp(p.b, -1e30f, 1.0f);
      }
      p.a = p.a * t.a;
      break;
    case TexEnv::kCombineInterpolate:  // Arg0·Arg2 + Arg1·(1 − Arg2): texture, PREVIOUS, PREVIOUS alpha
      p.r = t.r * p.a + p.r * (one - p.a);
      p.g = t.g * p.a + p.g * (one - p.a);
      p.b = t.b * p.a + p.b * (one - p.a);
      break;
  }
}

// A triangle's attribute planes at the four pixel centres of the quad whose lower-left pixel is (qx, qy),
// perspective-correct: plane(f/w) / plane(1/w).
struct QuadPlanes {
  QuadPlanes(TriangleAttributes a, int qx, int qy)
      : attr(a),
        dx((f32x4{0, 1, 0, 1} + static_cast<float>(qx)) + 0.5f - a.x0()),
        dy((f32x4{0, 0, 1, 1} + static_cast<float>(qy)) + 0.5f - a.y0()),
        w(1.0f / linear(0)) {}
  f32x4 linear(int k) const {
    const Plane p = attr.plane(k);
    return p.a0 + p.ax * dx + p.ay * dy;
  }
  f32x4 operator[](int k) const { return linear(k) * w; }
  sampling::QuadCoords coords(int plane) const { return {(*this)[plane], (*this)[plane + 1]}; }

  TriangleAttributes attr;
  f32x4 dx, dy, w;
};

// Colours of the pixels of `mask` in the quad whose lower-left pixel is (qx, qy).
[[gnu::always_inline]] inline void shade_quad(const FragmentProgram& program, TriangleAttributes attr, int qx,
                                             int qy, unsigned mask, QuadColour& out) {
  const QuadPlanes planes(attr, qx, qy);
  if (program.layout.colour) {
    out = {planes[1], planes[2], planes[3], planes[4]};
  } else {
    const f32x4 one = f32x4{} + 1.0f;
    out = {one, one, one, one};
  }
  for (int u = 0; u < program.layout.unit_count; ++u) {
    const UnitProgram& unit = program.units[u];
    sampling::QuadTexels texel;
    if (unit.sample_pair) {
      const UnitProgram& next = program.units[u + 1];
      sampling::QuadTexels next_texel;
      unit.sample_pair(*unit.texture, *next.texture, planes.coords(unit.plane), texel, next_texel);
      apply_env(unit.env, texel, out, program.clamp_fragments);
      apply_env(next.env, next_texel, out, program.clamp_fragments);
      ++u;
      continue;
    }
    unit.sample(*unit.texture, planes.coords(unit.plane), mask, texel);
    apply_env(unit.env, texel, out, program.clamp_fragments);
  }
}

// INTERPOLATE of two pixels in 8 bits: (T·a + P·(255−a) + 127) div 255 per RGB channel with a = P's alpha,
// alpha passing P through; x div 255 = (x + 1 + (x >> 8)) >> 8 for every x the sum can reach (≤ 65152).
inline std::uint64_t interpolate8(std::uint32_t t0, std::uint32_t t1, std::uint32_t p0, std::uint32_t p1) {
  using simd::u16x8;
  const u16x8 t = simd::widen_pair(t0, t1), p = simd::widen_pair(p0, p1);
#if defined(__clang__)
  const u16x8 a = __builtin_shufflevector(p, p, 3, 3, 3, 3, 7, 7, 7, 7);
#else
  const u16x8 a = __builtin_shuffle(p, u16x8{3, 3, 3, 3, 7, 7, 7, 7});
#endif
  const u16x8 x = t * a + p * (255 - a) + 127;
  const u16x8 q = (x + 1 + (x >> 8)) >> 8;
  const u16x8 alpha{0, 0, 0, 0xFFFF, 0, 0, 0, 0xFFFF};
  return simd::narrow_pair((q & ~alpha) | (p & alpha));
}

// shade_quad for FragmentProgram::eight_bit draws: the packed RGBA8 colours of the lanes of `mask`.
[[gnu::always_inline]] inline simd::u32x4 shade_quad8(const FragmentProgram& program, TriangleAttributes attr,
                                                      int qx, int qy, unsigned mask) {
  const QuadPlanes planes(attr, qx, qy);
  simd::u32x4 residual, metal;
  const UnitProgram& u0 = program.units[0];
  u0.sample8(*u0.texture, planes.coords(u0.plane), mask, residual);
  if (program.layout.unit_count == 1) return residual;
  const UnitProgram& u1 = program.units[1];
  u1.sample8(*u1.texture, planes.coords(u1.plane), mask, metal);
  std::uint64_t low = interpolate8(metal[0], metal[1], residual[0], residual[1]);
  std::uint64_t high = interpolate8(metal[2], metal[3], residual[2], residual[3]);
  return simd::u32x4{static_cast<std::uint32_t>(low), static_cast<std::uint32_t>(low >> 32),
                     static_cast<std::uint32_t>(high), static_cast<std::uint32_t>(high >> 32)};
}

inline std::uint32_t pack8(const float c[4]) {
  return std::uint32_t{float_to_unorm8(c[0])} | (std::uint32_t{float_to_unorm8(c[1])} << 8) |
         (std::uint32_t{float_to_unorm8(c[2])} << 16) | (std::uint32_t{float_to_unorm8(c[3])} << 24);
}

// round_half_even(clamp(c)·255) of every lane, packed: GL's float → unorm8 conversion.
inline simd::u32x4 pack8(const QuadColour& c) {
  auto channel = [](f32x4 v) {
    return reinterpret_cast<simd::u32x4>(simd::round_to_int(simd::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  return channel(c.r) | (channel(c.g) << 8) | (channel(c.b) << 16) | (channel(c.a) << 24);
}

inline void lane(const QuadColour& c, int k, float out[4]) {
  out[0] = c.r[k];
  out[1] = c.g[k];
  out[2] = c.b[k];
  out[3] = c.a[k];
}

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

// Blended fragments of an untextured triangle (Gouraud colour only, like the sphere-map meshes of §3.3, which
// add light by light). Without textures nothing needs a 2×2 quad, so each row's exact span (row_spans) is shaded
// four pixels at a time; colours are exactly those of shade_quad (the same plane arithmetic per pixel), blended
// pixel by pixel in submission order. Small triangles only (32-bit edges); returns the fragments shaded.
std::size_t blend_gouraud(const DrawState& state, const TriangleCoverage& tri, TriangleAttributes attr, int x0,
                          int y0, int x1, int y1, Framebuffer& fb) {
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

// Phase 2 of a tile drawn with blending off: every quad of the dirty rectangle is shaded once per triangle
// visible in it (its ids from phase 1), and written. Returns the pixels shaded. Inlined into a baseline and an
// AVX2 copy (FragmentProgram::shade_visible picks one at run time): the fragment stage's plane arithmetic gains
// most from VEX's broadcasts and three-operand forms; lane for lane the same operations (AVX2 implies no FMA),
// so the same bits.
[[gnu::always_inline]] inline std::size_t shade_visible_body(const FragmentProgram& program, const Chunk* chunks,
                                                             const std::uint32_t* ids, int tx0, int ty0,
                                                             int dirty_x0, int dirty_y0, int dirty_x1, int dirty_y1,
                                                             Framebuffer& fb) {
  std::size_t shaded_here = 0;
  // Slots outside the tile's part of the picture keep kNoTriangle, so quads need no bounds checks.
  static constexpr std::uint8_t kLanes[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
  for (int qy = dirty_y0 & ~1; qy <= dirty_y1; qy += 2) {
    const std::uint32_t* row0 = ids + static_cast<std::size_t>(qy - ty0) * kTileSize;
    const std::uint32_t* row1 = row0 + kTileSize;
    for (int qx = dirty_x0 & ~1; qx <= dirty_x1; qx += 2) {
      const int i = qx - tx0;
      const std::uint32_t id[4] = {row0[i], row0[i + 1], row1[i], row1[i + 1]};
      // Setup wrote the attributes long before: ask for those of the triangles two quads on.
      if (i + 5 < kTileSize) {
        for (const std::uint32_t ahead : {row0[i + 4], row1[i + 5]})
          if (ahead != kNoTriangle) prefetch(chunks[ahead >> 16].triangles.attributes(ahead & 0xFFFFu).data, 2);
      }
      // Most quads inside a surface belong to one triangle: then there is one group of four.
      const bool whole = id[0] == id[1] && id[0] == id[2] && id[0] == id[3];
      if (whole && id[0] == kNoTriangle) continue;
      unsigned done = 0;
      for (int k = 0; k < 4; ++k) {
        if (id[k] == kNoTriangle || (done & (1u << k))) continue;
        unsigned mask = 0xFu;
        if (!whole) {
          mask = 1u << k;
          for (int j = k + 1; j < 4; ++j)
            if (id[j] == id[k]) mask |= 1u << j;
        }
        done |= mask;
        const TriangleAttributes attr = chunks[id[k] >> 16].triangles.attributes(id[k] & 0xFFFFu);
        if (program.eight_bit) {
          const simd::u32x4 packed = shade_quad8(program, attr, qx, qy, mask);
          if (mask == 0xFu) {
            std::memcpy(fb.colour8_row(qy) + qx, &packed, 8);
            std::memcpy(fb.colour8_row(qy + 1) + qx, reinterpret_cast<const char*>(&packed) + 8, 8);
          } else {
            for (int j = 0; j < 4; ++j)
              if (mask & (1u << j)) fb.colour8_row(qy + (j >> 1))[qx + (j & 1)] = packed[j];
          }
        } else {
          QuadColour colour;
          shade_quad(program, attr, qx, qy, mask, colour);
          if (fb.format() == Framebuffer::Format::kRgba8) {
            const simd::u32x4 packed = pack8(colour);
            for (int j = 0; j < 4; ++j)
              if (mask & (1u << j)) fb.colour8_row(qy + (j >> 1))[qx + (j & 1)] = packed[j];
          } else {
            f32x4 px[4] = {colour.r, colour.g, colour.b, colour.a};
            simd::transpose4(px[0], px[1], px[2], px[3]);  // channel vectors → one RGBA vector per pixel
            for (int j = 0; j < 4; ++j)
              if (mask & (1u << j))
                std::memcpy(&fb.colourf_row(qy + (j >> 1))[qx + (j & 1)].r, &px[j], sizeof px[j]);  // 4 floats
          }
        }
        shaded_here += kLanes[mask];
      }
    }
  }
  return shaded_here;
}

std::size_t shade_visible(const FragmentProgram& program, const Chunk* chunks, const std::uint32_t* ids, int tx0,
                          int ty0, int dirty_x0, int dirty_y0, int dirty_x1, int dirty_y1, Framebuffer& fb) {
  return shade_visible_body(program, chunks, ids, tx0, ty0, dirty_x0, dirty_y0, dirty_x1, dirty_y1, fb);
}

#if defined(__x86_64__)
[[gnu::target("avx2")]] std::size_t shade_visible_avx2(const FragmentProgram& program, const Chunk* chunks,
                                                       const std::uint32_t* ids, int tx0, int ty0, int dirty_x0,
                                                       int dirty_y0, int dirty_x1, int dirty_y1, Framebuffer& fb) {
  return shade_visible_body(program, chunks, ids, tx0, ty0, dirty_x0, dirty_y0, dirty_x1, dirty_y1, fb);
}
#endif

}  // namespace

struct Rasterizer::Impl {
  explicit Impl(ThreadPool& p) : pool(p) {}
  ThreadPool& pool;
  std::vector<ClipVertex> vertices;
  std::vector<std::size_t> vertex_base, chunk_base;  // per batch of a draw, and one past the last
  std::vector<Chunk> chunks;  // kept between draws to reuse their memory
  std::size_t active_chunks = 0;
  std::vector<std::vector<std::uint32_t>> tile_ids;  // per worker
  std::vector<std::size_t> shaded;                   // per worker
  Statistics statistics;

  void raster_tile(int tile, int tiles_x, unsigned worker, const DrawState& state, const FragmentProgram& program,
                   const ClearValues* clear_first, Framebuffer& fb);
};

void allow_wide_vectors(bool allowed) { wide_vectors_allowed.store(allowed, std::memory_order_relaxed); }

Rasterizer::Rasterizer(ThreadPool& pool) : impl_(std::make_unique<Impl>(pool)) {}
Rasterizer::~Rasterizer() = default;
const Rasterizer::Statistics& Rasterizer::last_draw() const { return impl_->statistics; }

void Rasterizer::clear(Framebuffer& target, const RgbaF& colour, float depth) {
  constexpr int kBand = 32;  // rows per work item
  const int bands = (target.height() + kBand - 1) / kBand;
  impl_->pool.parallel_for(static_cast<std::size_t>(bands), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand;
    target.clear_rows(y0, std::min(target.height(), y0 + kBand), colour, depth);
  });
}

void Rasterizer::draw(const Mesh& mesh, const DrawState& state, Framebuffer& target,
                      const ClearValues* clear_first) {
  VertexArrays arrays;
  arrays.positions = mesh.positions;
  arrays.normals = mesh.normals;
  arrays.uvs = mesh.uvs;
  arrays.triangles = mesh.triangles;
  draw(arrays, state, target, clear_first);
}

void Rasterizer::draw(const VertexArrays& in, const DrawState& state, Framebuffer& target,
                      const ClearValues* clear_first) {
  draw_batches({&in, 1}, false, {}, state, target, clear_first);
}

void Rasterizer::draw(std::span<const VertexArrays> batches, const DrawState& state, Framebuffer& target,
                      const ClearValues* clear_first, std::span<const std::uint32_t> placement) {
#ifndef NDEBUG
  if (!placement.empty()) {  // a permutation: every batch set up once, by one thread
    assert(placement.size() == batches.size());
    std::vector<bool> seen(batches.size(), false);
    for (const std::uint32_t b : placement) {
      assert(b < batches.size() && !seen[b]);
      seen[b] = true;
    }
  }
#endif
  draw_batches(batches, true, placement, state, target, clear_first);
}

void Rasterizer::draw_batches(std::span<const VertexArrays> batches, bool batch_per_item,
                              std::span<const std::uint32_t> placement, const DrawState& state,
                              Framebuffer& target, const ClearValues* clear_first) {
  Impl& m = *impl_;
  m.statistics = {};
  for (const VertexArrays& in : batches) m.statistics.triangles_in += in.triangles.size();
  if (target.width() <= 0 || target.height() <= 0 || target.width() > kMaxViewport ||
      target.height() > kMaxViewport)
    return;
  if (m.statistics.triangles_in == 0) {
    if (clear_first) clear(target, clear_first->colour, clear_first->depth);
    return;
  }

  // Each batch's vertices from vertex_base[b] on, its triangles in chunks from chunk_base[b] on.
  const std::size_t batch_count = batches.size();
  m.vertex_base.assign(batch_count + 1, 0);
  m.chunk_base.assign(batch_count + 1, 0);
  for (std::size_t b = 0; b < batch_count; ++b) {
    const VertexArrays& in = batches[b];
    assert(in.normals.empty() || in.normals.size() == in.positions.size());
    assert(in.uvs.empty() || in.uvs.size() == in.positions.size());
    assert(in.colours.empty() || in.colours.size() == in.positions.size());
    m.vertex_base[b + 1] = m.vertex_base[b] + in.positions.size();
    m.chunk_base[b + 1] = m.chunk_base[b] + (in.triangles.size() + kChunkTriangles - 1) / kChunkTriangles;
  }
  const VertexProgram vertex_program(state);
  const AttributeLayout layout(state);
  m.vertices.resize(m.vertex_base[batch_count]);
  const int tiles_x = (target.width() + kTileSize - 1) / kTileSize;
  const int tiles_y = (target.height() + kTileSize - 1) / kTileSize;
  const std::size_t tile_count = static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y);
  const std::size_t chunk_count = m.chunk_base[batch_count];
  assert(chunk_count <= 0x10000);  // a chunk index must fit the upper half of a triangle id
  if (m.chunks.size() < chunk_count) m.chunks.resize(chunk_count);
  m.active_chunks = chunk_count;
  const bool culls_ccw = (state.cull == CullFace::kFront) == state.front_ccw;
  const SetupTarget setup_target{target.width(), target.height(), state.cull != CullFace::kNone && culls_ccw,
                                 state.cull != CullFace::kNone && !culls_ccw};

  // 1. Vertices.
  auto run_vertices = [&](std::size_t b, std::size_t begin, std::size_t end) {
    ClipVertex* out = m.vertices.data() + m.vertex_base[b];
    run_vertex_stage(vertex_program, batches[b], begin, end, out);
    for (std::size_t i = begin; i < end; ++i) project_vertex(out[i], target.width(), target.height(), layout);
  };
  // 2. Setup and binning, chunk by chunk.
  auto set_up = [&](std::size_t b, std::size_t c) {
    const VertexArrays& in = batches[b];
    const ClipVertex* vertices = m.vertices.data() + m.vertex_base[b];
    const std::size_t vertex_count = in.positions.size();
    Chunk& chunk = m.chunks[c];
    chunk.triangles.reset(layout.stride());
    const std::size_t begin = (c - m.chunk_base[b]) * kChunkTriangles;
    const std::size_t end = std::min(in.triangles.size(), begin + kChunkTriangles);
    for (std::size_t t = begin; t < end; ++t) {
      const glm::uvec3& tri = in.triangles[t];
      if (tri.x >= vertex_count || tri.y >= vertex_count || tri.z >= vertex_count) continue;
      setup_triangle(vertices[tri.x], vertices[tri.y], vertices[tri.z], setup_target, layout, chunk.triangles);
    }
    chunk.offsets.assign(tile_count + 1, 0);
    auto for_each_tile = [&](const TriangleCoverage& tri, auto&& visit) {
      // Bounding boxes lie inside the viewport, so the coordinates are not negative.
      const unsigned tx0 = static_cast<unsigned>(tri.x0) / kTileSize, tx1 = static_cast<unsigned>(tri.x1) / kTileSize;
      const unsigned ty0 = static_cast<unsigned>(tri.y0) / kTileSize, ty1 = static_cast<unsigned>(tri.y1) / kTileSize;
      for (unsigned ty = ty0; ty <= ty1; ++ty)
        for (unsigned tx = tx0; tx <= tx1; ++tx) visit(std::size_t{ty} * static_cast<std::size_t>(tiles_x) + tx);
    };
    const std::size_t kept = chunk.triangles.size();
    for (std::size_t i = 0; i < kept; ++i)
      for_each_tile(chunk.triangles.coverage(i), [&](std::size_t t) { ++chunk.offsets[t + 1]; });
    for (std::size_t t = 0; t < tile_count; ++t) chunk.offsets[t + 1] += chunk.offsets[t];
    chunk.entries.resize(chunk.offsets[tile_count]);
    std::vector<std::uint32_t> fill(chunk.offsets.begin(), chunk.offsets.end() - 1);
    for (std::size_t i = 0; i < kept; ++i)
      for_each_tile(chunk.triangles.coverage(i),
                    [&](std::size_t t) { chunk.entries[fill[t]++] = static_cast<std::uint16_t>(i); });
  };
  if (batch_per_item) {
    // Both stages of a batch on one thread: a batch made on that thread is read from its cache, and so are
    // the vertices its setup reads.
    m.pool.parallel_for(batch_count, [&](std::size_t item, unsigned) {
      const std::size_t b = placement.empty() ? item : placement[item];
      run_vertices(b, 0, batches[b].positions.size());
      for (std::size_t c = m.chunk_base[b]; c < m.chunk_base[b + 1]; ++c) set_up(b, c);
    });
  } else {
    for (std::size_t b = 0; b < batch_count; ++b) {
      const std::size_t vertex_count = batches[b].positions.size();
      m.pool.parallel_for((vertex_count + kVertexBatch - 1) / kVertexBatch, [&](std::size_t item, unsigned) {
        const std::size_t begin = item * kVertexBatch;
        run_vertices(b, begin, std::min(vertex_count, begin + kVertexBatch));
      });
      m.pool.parallel_for(m.chunk_base[b + 1] - m.chunk_base[b],
                          [&](std::size_t item, unsigned) { set_up(b, m.chunk_base[b] + item); });
    }
  }
  for (std::size_t c = 0; c < chunk_count; ++c) m.statistics.triangles_set_up += m.chunks[c].triangles.size();

  // 3. Tiles.
  const FragmentProgram program(state, target.format());
  m.tile_ids.resize(m.pool.size());
  m.shaded.assign(m.pool.size(), 0);
  m.pool.parallel_for(tile_count, [&](std::size_t tile, unsigned worker) {
    m.raster_tile(static_cast<int>(tile), tiles_x, worker, state, program, clear_first, target);
  });
  for (std::size_t n : m.shaded) m.statistics.fragments_shaded += n;
}

void Rasterizer::Impl::raster_tile(int tile, int tiles_x, unsigned worker, const DrawState& state,
                                   const FragmentProgram& program, const ClearValues* clear_first,
                                   Framebuffer& fb) {
  const int tx0 = (tile % tiles_x) * kTileSize, ty0 = (tile / tiles_x) * kTileSize;
  const int tx1 = std::min(fb.width(), tx0 + kTileSize) - 1, ty1 = std::min(fb.height(), ty0 + kTileSize) - 1;
  if (clear_first) fb.clear_rect(tx0, ty0, tx1, ty1, clear_first->colour, clear_first->depth);
  const bool deferred = state.blend == Blend::kOff;
  const bool test = state.depth_test, write_depth = state.depth_test && state.depth_write;
  std::vector<std::uint32_t>& ids = tile_ids[worker];
  // Kept all kNoTriangle between tiles: each tile resets only the rectangle it wrote.
  if (ids.size() != static_cast<std::size_t>(kTileSize) * kTileSize)
    ids.assign(static_cast<std::size_t>(kTileSize) * kTileSize, kNoTriangle);
  std::size_t shaded_here = 0;
  int dirty_x0 = tx1 + 1, dirty_y0 = ty1 + 1, dirty_x1 = tx0 - 1, dirty_y1 = ty0 - 1;  // phase 2 skips the rest
  for (std::size_t c = 0; c < active_chunks; ++c) {
    const Chunk& chunk = chunks[c];
    const std::uint32_t end = chunk.offsets[static_cast<std::size_t>(tile) + 1];
    for (std::uint32_t e = chunk.offsets[static_cast<std::size_t>(tile)]; e < end; ++e) {
      // Setup wrote megabytes since this record: ask for it a few triangles ahead (a 96-byte record spans two
      // cache lines), or the pass waits on memory for every small triangle.
      if (e + kPrefetchAhead < end) prefetch(&chunk.triangles.coverage(chunk.entries[e + kPrefetchAhead]), 2);
      const std::uint16_t index = chunk.entries[e];
      const TriangleCoverage& tri = chunk.triangles.coverage(index);
      const int x0 = std::max<int>(tri.x0, tx0), x1 = std::min<int>(tri.x1, tx1);
      const int y0 = std::max<int>(tri.y0, ty0), y1 = std::min<int>(tri.y1, ty1);
      const std::int64_t* edge_c = chunk.triangles.edge_constants(tri);
      if (x0 > x1 || y0 > y1) continue;
      if (deferred) {
        dirty_x0 = std::min(dirty_x0, x0);
        dirty_y0 = std::min(dirty_y0, y0);
        dirty_x1 = std::max(dirty_x1, x1);
        dirty_y1 = std::max(dirty_y1, y1);
        const std::uint32_t id = (static_cast<std::uint32_t>(c) << 16) | index;
        program.cover(tri, edge_c, x0, y0, x1, y1, tx1, fb,
                      ids.data() + static_cast<std::ptrdiff_t>(y0 - ty0) * kTileSize + (x0 - tx0), id);
      } else if (program.gouraud_only && tri.small()) {
        shaded_here += blend_gouraud(state, tri, chunk.triangles.attributes(index), x0, y0, x1, y1, fb);
      } else {
        const TriangleAttributes attr = chunk.triangles.attributes(index);
        for (int qy = y0 & ~1; qy <= y1; qy += 2) {
          for (int qx = x0 & ~1; qx <= x1; qx += 2) {
            unsigned mask = 0;
            float z[4];
            for (int k = 0; k < 4; ++k) {
              int x = qx + (k & 1), y = qy + (k >> 1);
              if (x < x0 || x > x1 || y < y0 || y > y1) continue;
              if (!covers(tri, edge_c, x, y)) continue;
              z[k] = depth_at(tri.z, x, y);
              if (test && !depth_passes(state.depth_func, z[k], fb.depth_row(y)[x])) continue;
              mask |= 1u << k;
            }
            if (!mask) continue;
            QuadColour colour;
            shade_quad(program, attr, qx, qy, mask, colour);
            for (int k = 0; k < 4; ++k) {
              if (!(mask & (1u << k))) continue;
              int x = qx + (k & 1), y = qy + (k >> 1);
              if (write_depth) fb.depth_row(y)[x] = z[k];
              float rgba[4];
              lane(colour, k, rgba);
              write_pixel(fb, state.blend, x, y, rgba);
              ++shaded_here;
            }
          }
        }
      }
    }
  }

  if (deferred) {
    shaded_here += program.shade_visible(program, chunks.data(), ids.data(), tx0, ty0, dirty_x0, dirty_y0, dirty_x1,
                                         dirty_y1, fb);
    for (int y = dirty_y0; y <= dirty_y1; ++y) {
      std::uint32_t* row = ids.data() + static_cast<std::size_t>(y - ty0) * kTileSize;
      std::fill(row + (dirty_x0 - tx0), row + (dirty_x1 - tx0) + 1, kNoTriangle);
    }
  }
  shaded[worker] += shaded_here;
}

}  // namespace urushi
