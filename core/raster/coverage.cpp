#include "core/raster/coverage.h"

#include <cstdint>

#include "core/raster/bins.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/raster/coverage.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::raster {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
constexpr bool kMaskedStores = true;  // vpmaskmovd and AVX-512's masked moves neither load nor fault
#else
constexpr bool kMaskedStores = false;
#endif

// Edges in int64, one pixel at a time: for triangles whose edge values do not fit 32 bits.
template <DepthFunc func, bool test, bool write>
void cover_large(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1, Framebuffer& fb,
                 std::uint32_t* ids, std::uint32_t id) {  // ids: the slot of pixel (x0, y0)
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

// One row of cover(): the pixels x0…x1 (`depth` and `id_row` at x0), the edges at x0 in e0…e2 and their steps of
// a vector's width in stride0…stride2, the depth plane's value at the row's x = 0 in z_row and its slope zx.
// skip_empty: whether a step whose lanes are all outside is skipped. Without it such a step's test and masked
// stores leave the pixels as they were (the same bits) at no branch: a sample's row of a triangle a few pixels
// big is empty or not at random, and the mispredicted skip cost more than the step it saved. A row of several
// steps (a large triangle's) keeps the skip: there its branch is predictable and saves whole empty steps.
template <DepthFunc func, bool test, bool write, class DI>
HWY_INLINE void cover_row(DI di, hn::Vec<DI> e0, hn::Vec<DI> e1, hn::Vec<DI> e2, hn::Vec<DI> stride0,
                          hn::Vec<DI> stride1, hn::Vec<DI> stride2, float z_row_value, float zx_value, int x0, int x1,
                          int tile_x1, bool skip_empty, float* depth, std::uint32_t* id_row, std::uint32_t id) {
  const hn::RebindToUnsigned<DI> du;
  const hn::RebindToFloat<DI> df;
  const int lanes = static_cast<int>(hn::Lanes(di));
  const auto outside = hn::Set(di, -1);  // K ≥ 0 is K > −1
  const auto lanef = hn::Iota(df, 0.0f), zx = hn::Set(df, zx_value), zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  const auto id_lanes = hn::Set(du, id);
  const auto z_row = hn::Set(df, z_row_value);
  for (int x = x0, i = 0; x <= x1;
       x += lanes, i += lanes, e0 = hn::Add(e0, stride0), e1 = hn::Add(e1, stride1), e2 = hn::Add(e2, stride2)) {
    // Lanes right of x1 need no mask inside the tile: there they lie outside the triangle's bounding box,
    // which holds every covered pixel, so the edge test already rejects them.
    const auto inside = hn::Gt(hn::Or(hn::Or(e0, e1), e2), outside);
    if (skip_empty && hn::AllFalse(di, inside)) continue;
    // clamp_depth's order of comparisons: NaN becomes 0.
    auto z = hn::Add(z_row, hn::Mul(zx, hn::Add(lanef, hn::Set(df, static_cast<float>(x)))));
    z = hn::IfThenElse(hn::Gt(z, zero), z, zero);
    z = hn::IfThenElse(hn::Lt(z, one), z, one);
    if (x + lanes - 1 <= tile_x1) {
      auto d = hn::LoadU(df, depth + i);
      auto pass = hn::RebindMask(df, inside);
      if constexpr (test) {
        if constexpr (func == DepthFunc::kLess) pass = hn::And(pass, hn::Lt(z, d));
        if constexpr (func == DepthFunc::kLequal) pass = hn::And(pass, hn::Le(z, d));
      }
      if constexpr (write) hn::StoreU(hn::IfThenElse(pass, z, d), df, depth + i);
      hn::StoreU(hn::IfThenElse(hn::RebindMask(du, pass), id_lanes, hn::LoadU(du, id_row + i)), du, id_row + i);
    } else if constexpr (kMaskedStores) {
      const auto in_tile = hn::FirstN(df, static_cast<std::size_t>(tile_x1 - x + 1));
      auto pass = hn::And(hn::RebindMask(df, inside), in_tile);
      if constexpr (test && func != DepthFunc::kAlways) {
        const auto d = hn::MaskedLoad(in_tile, df, depth + i);
        pass = hn::And(pass, func == DepthFunc::kLess ? hn::Lt(z, d) : hn::Le(z, d));
      }
      if constexpr (write) hn::BlendedStore(z, pass, df, depth + i);
      hn::BlendedStore(id_lanes, hn::RebindMask(du, pass), du, id_row + i);
    } else {
      constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(std::int32_t);
      std::int32_t in[kMaxLanes];
      float zs[kMaxLanes];
      hn::StoreU(hn::VecFromMask(di, inside), di, in);
      hn::StoreU(z, df, zs);
      for (int k = 0; k < lanes && x + k <= x1; ++k)
        if (in[k]) cover_pixel<func, test, write>(zs[k], depth[i + k], id_row[i + k], id);
    }
  }
}

// The first pass of deferred shading for one triangle in one tile: coverage and the depth test, leaving in
// `ids` (its slot for pixel (x0, y0); rows kTileSize apart) the triangle whose fragment last passed. A row's
// pixels are tested as many at a time as the target's vectors hold 32-bit lanes (4 to 16 on x86-64's vector
// targets, one on the SCALAR baseline; the bowl's and the kiosk's triangles are a few pixels wide, so most rows
// take one step), with the edges in 32-bit integers (see TriangleCoverage) and the depth in float: per lane the
// same operations on every target, so the same bits. Specialised per depth state, so that the inner loop carries
// no state. `tile_x1` bounds the vector stores: pixels right of the tile belong to another thread, so a step
// that would cross the tile's edge stores under a mask where the target's masked stores leave the other lanes
// untouched, and lane by lane elsewhere (there a masked store is a load and a store, which would race with the
// neighbouring tile's thread).
template <DepthFunc func, bool test, bool write>
void cover(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1, int tile_x1,
           Framebuffer& fb, std::uint32_t* ids, std::uint32_t id) {
  if (!tri.small()) return cover_large<func, test, write>(tri, c, x0, y0, x1, y1, fb, ids, id);
  const hn::ScalableTag<std::int32_t> di;
  using VI = hn::Vec<decltype(di)>;
  const int lanes = static_cast<int>(hn::Lanes(di));
  const int dx = x0 - tri.x0, dy = y0 - tri.y0;
  std::int32_t r0 = tri.k0[0] + tri.a[0] * dx + tri.b[0] * dy, r1 = tri.k0[1] + tri.a[1] * dx + tri.b[1] * dy,
               r2 = tri.k0[2] + tri.a[2] * dx + tri.b[2] * dy;
  const VI lane = hn::Iota(di, 0);
  const VI step0 = hn::Mul(lane, hn::Set(di, tri.a[0])), step1 = hn::Mul(lane, hn::Set(di, tri.a[1])),
           step2 = hn::Mul(lane, hn::Set(di, tri.a[2]));
  const VI stride0 = hn::Set(di, lanes * tri.a[0]), stride1 = hn::Set(di, lanes * tri.a[1]),
           stride2 = hn::Set(di, lanes * tri.a[2]);
  for (int y = y0; y <= y1; ++y, r0 += tri.b[0], r1 += tri.b[1], r2 += tri.b[2]) {
    VI e0 = hn::Add(hn::Set(di, r0), step0), e1 = hn::Add(hn::Set(di, r1), step1), e2 = hn::Add(hn::Set(di, r2), step2);
    float* depth = fb.depth_row(y) + x0;
    std::uint32_t* id_row = ids + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
    cover_row<func, test, write>(di, e0, e1, e2, stride0, stride1, stride2, tri.z.a0 + tri.z.ay * static_cast<float>(y),
                                 tri.z.ax, x0, x1, tile_x1, x1 - x0 >= lanes, depth, id_row, id);
  }
}

// cover() for every sample of a multisampled target: the same operations per sample, lane and row, so the same
// bits as four calls of cover() on the moved triangles; the row loop is shared.
template <DepthFunc func, bool test, bool write>
void cover_samples(const TriangleCoverage& tri, const std::int64_t* c, int x0, int y0, int x1, int y1, int tile_x1,
                   Framebuffer& fb, std::uint32_t* const* ids, std::uint32_t id) {
  const int samples = fb.samples();
  if (!tri.small()) {
    for (int s = 0; s < samples; ++s) {
      std::int64_t shifted[3];
      const TriangleCoverage moved = at_sample(tri, c, s, shifted);
      cover_large<func, test, write>(moved, shifted, x0, y0, x1, y1, fb.sample_plane(s), ids[s], id);
    }
    return;
  }
  const hn::CappedTag<std::int32_t, 8> di;  // rows of a few pixels: wider vectors only move more memory
  using VI = hn::Vec<decltype(di)>;
  const int lanes = static_cast<int>(hn::Lanes(di));
  const int dx = x0 - tri.x0, dy = y0 - tri.y0;
  // at_sample's K_s and depth plane, without copying the whole triangle per sample: the copy's wide store and
  // the narrow loads from it that follow do not forward, and stalled the pass.
  std::int32_t r[Framebuffer::kMaxSamples][3];
  float z_a0[Framebuffer::kMaxSamples];
  for (int s = 0; s < samples; ++s) {
    const int ox = kSampleOffsets[s][0], oy = kSampleOffsets[s][1];
    for (int e = 0; e < 3; ++e) {
      const std::int64_t move = std::int64_t{tri.a[e]} * ox + std::int64_t{tri.b[e]} * oy;
      const std::int32_t k = tri.k0[e] + static_cast<std::int32_t>((std::int64_t{tri.rem[e]} + move) >> kSubpixelBits);
      r[s][e] = k + tri.a[e] * dx + tri.b[e] * dy;
    }
    const float fx = static_cast<float>(ox) / kSubpixelOne, fy = static_cast<float>(oy) / kSubpixelOne;
    z_a0[s] = tri.z.a0 + (tri.z.ax * fx + tri.z.ay * fy);
  }
  const VI lane = hn::Iota(di, 0);
  const VI step0 = hn::Mul(lane, hn::Set(di, tri.a[0])), step1 = hn::Mul(lane, hn::Set(di, tri.a[1])),
           step2 = hn::Mul(lane, hn::Set(di, tri.a[2]));
  const VI stride0 = hn::Set(di, lanes * tri.a[0]), stride1 = hn::Set(di, lanes * tri.a[1]),
           stride2 = hn::Set(di, lanes * tri.a[2]);
  // Sample by sample, each walking all rows as cover() does: the edges stay in registers, where a loop over the
  // samples inside each row kept them in memory. The samples' planes and ids are apart, so the order moves no bit.
  for (int s = 0; s < samples; ++s) {
    Framebuffer& plane = fb.sample_plane(s);
    std::int32_t r0 = r[s][0], r1 = r[s][1], r2 = r[s][2];
    for (int y = y0; y <= y1; ++y, r0 += tri.b[0], r1 += tri.b[1], r2 += tri.b[2]) {
      const VI e0 = hn::Add(hn::Set(di, r0), step0), e1 = hn::Add(hn::Set(di, r1), step1),
               e2 = hn::Add(hn::Set(di, r2), step2);
      float* depth = plane.depth_row(y) + x0;
      std::uint32_t* id_row = ids[s] + static_cast<std::ptrdiff_t>(y - y0) * kTileSize;
      cover_row<func, test, write>(di, e0, e1, e2, stride0, stride1, stride2,
                                   z_a0[s] + tri.z.ay * static_cast<float>(y), tri.z.ax, x0, x1, tile_x1, false, depth,
                                   id_row, id);
    }
  }
}

template <DepthFunc func>
CoverSamplesFn select_cover_samples(bool test, bool write) {
  if (!test) return &cover_samples<func, false, false>;
  return write ? &cover_samples<func, true, true> : &cover_samples<func, true, false>;
}

template <DepthFunc func>
CoverFn select_cover(bool test, bool write) {
  if (!test) return &cover<func, false, false>;
  return write ? &cover<func, true, true> : &cover<func, true, false>;
}

}  // namespace

CoverFn SelectCover(const DrawState& s) {
  switch (s.depth_func) {
    case DepthFunc::kLess:
      return select_cover<DepthFunc::kLess>(s.depth_test, s.depth_write);
    case DepthFunc::kLequal:
      return select_cover<DepthFunc::kLequal>(s.depth_test, s.depth_write);
    case DepthFunc::kAlways:
      return select_cover<DepthFunc::kAlways>(s.depth_test, s.depth_write);
  }
  return nullptr;
}

CoverSamplesFn SelectCoverSamples(const DrawState& s) {
  switch (s.depth_func) {
    case DepthFunc::kLess:
      return select_cover_samples<DepthFunc::kLess>(s.depth_test, s.depth_write);
    case DepthFunc::kLequal:
      return select_cover_samples<DepthFunc::kLequal>(s.depth_test, s.depth_write);
    case DepthFunc::kAlways:
      return select_cover_samples<DepthFunc::kAlways>(s.depth_test, s.depth_write);
  }
  return nullptr;
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::raster
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::raster {

HWY_EXPORT(SelectCover);
HWY_EXPORT(SelectCoverSamples);

CoverFn select_cover(const DrawState& state) {
  return HWY_DYNAMIC_DISPATCH(SelectCover)(state);
}

CoverSamplesFn select_cover_samples(const DrawState& state) {
  return HWY_DYNAMIC_DISPATCH(SelectCoverSamples)(state);
}

}  // namespace urushi::raster
#endif
