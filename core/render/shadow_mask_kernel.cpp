#include "core/render/shadow_mask_kernel.h"

#include <algorithm>
#include <cstdint>
#include <vector>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/render/shadow_mask_kernel.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::shadow_kernel {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;

// One row's eye-space points, structure of arrays, with one element either side repeating the row's ends (the
// scalar formula clamped its neighbours to the frame) and room for a whole vector past the end.
struct EyeRow {
  std::vector<float> ex, ey, ez, ew, px, py, pz;
  void resize(std::size_t n) {
    for (auto* v : {&ex, &ey, &ez, &ew, &px, &py, &pz}) v->resize(n);
  }
};

// std::max(a, b), std::min(a, b) and std::clamp's comparisons, lane by lane: Highway's Min and Max may answer
// otherwise for −0 and NaN.
HWY_INLINE VF max_of(VF a, VF b) {
  return hn::IfThenElse(hn::Lt(a, b), b, a);
}
HWY_INLINE VF min_of(VF a, VF b) {
  return hn::IfThenElse(hn::Lt(b, a), b, a);
}
HWY_INLINE VF clamp_of(VF v, VF lo, VF hi) {
  return hn::IfThenElse(hn::Lt(v, lo), lo, hn::IfThenElse(hn::Lt(hi, v), hi, v));
}

// glm's dot of two vec4: (x·x' + y·y') + (z·z' + w·w').
HWY_INLINE VF dot4(const glm::vec4& plane, VF x, VF y, VF z, VF w) {
  const DF df;
  return hn::Add(hn::Add(hn::Mul(hn::Set(df, plane.x), x), hn::Mul(hn::Set(df, plane.y), y)),
                 hn::Add(hn::Mul(hn::Set(df, plane.z), z), hn::Mul(hn::Set(df, plane.w), w)));
}

// glm's dot of two vec3: (x·x' + y·y') + z·z'.
HWY_INLINE VF dot3(VF ax, VF ay, VF az, VF bx, VF by, VF bz) {
  return hn::Add(hn::Add(hn::Mul(ax, bx), hn::Mul(ay, by)), hn::Mul(az, bz));
}

void unproject_row(const Framebuffer& picture, const glm::mat4& m, int y, EyeRow& out) {
  const DF df;
  const DI di;
  const std::size_t lanes = hn::Lanes(df);
  const int width = picture.width();
  const float sx = 2.0f / static_cast<float>(width), sy = 2.0f / static_cast<float>(picture.height());
  const float* depth = picture.depth_row(y);
  const float cy = (static_cast<float>(y) + 0.5f) * sy - 1.0f;
  const VF vcy = hn::Set(df, cy), half = hn::Set(df, 0.5f), one = hn::Set(df, 1.0f), two = hn::Set(df, 2.0f);
  const VF vsx = hn::Set(df, sx);
  HWY_ALIGN float z_lanes[HWY_MAX_BYTES / sizeof(float)];
  // glm's mat4 · vec4: (m₀·x + m₁·y) + (m₂·z + m₃·w), w = 1.
  for (int x = 0; x < width; x += static_cast<int>(lanes)) {
    for (std::size_t k = 0; k < lanes; ++k) z_lanes[k] = depth[std::min(x + static_cast<int>(k), width - 1)];
    const VF fx = hn::ConvertTo(df, hn::Add(hn::Iota(di, 0), hn::Set(di, x)));
    const VF cx = hn::Sub(hn::Mul(hn::Add(fx, half), vsx), one);
    const VF cz = hn::Sub(hn::Mul(hn::Load(df, z_lanes), two), one);
    // One row of the product at a time: SVE's sizeless vectors cannot be array elements.
    const auto component = [&](int c) {
      const VF a = hn::Add(hn::Mul(hn::Set(df, m[0][c]), cx), hn::Mul(hn::Set(df, m[1][c]), vcy));
      const VF b = hn::Add(hn::Mul(hn::Set(df, m[2][c]), cz), hn::Mul(hn::Set(df, m[3][c]), one));
      return hn::Add(a, b);
    };
    const VF ex = component(0), ey = component(1), ez = component(2), ew = component(3);
    const std::size_t i = static_cast<std::size_t>(x) + 1;
    hn::StoreU(ex, df, out.ex.data() + i);
    hn::StoreU(ey, df, out.ey.data() + i);
    hn::StoreU(ez, df, out.ez.data() + i);
    hn::StoreU(ew, df, out.ew.data() + i);
    hn::StoreU(hn::Div(ex, ew), df, out.px.data() + i);
    hn::StoreU(hn::Div(ey, ew), df, out.py.data() + i);
    hn::StoreU(hn::Div(ez, ew), df, out.pz.data() + i);
  }
  for (auto* v : {&out.ex, &out.ey, &out.ez, &out.ew, &out.px, &out.py, &out.pz}) {
    (*v)[0] = (*v)[1];
    std::fill(v->begin() + width + 1, v->end(), (*v)[static_cast<std::size_t>(width)]);
  }
}

// The difference to the neighbour that is nearer in depth, from the pixel outwards (shadow_mask.h).
HWY_INLINE void tangent(VF ax, VF ay, VF az, VF px, VF py, VF pz, VF bx, VF by, VF bz, VF& tx, VF& ty, VF& tz) {
  const auto to_b = hn::Le(hn::Abs(hn::Sub(bz, pz)), hn::Abs(hn::Sub(az, pz)));
  tx = hn::IfThenElse(to_b, hn::Sub(bx, px), hn::Sub(px, ax));
  ty = hn::IfThenElse(to_b, hn::Sub(by, py), hn::Sub(py, ay));
  tz = hn::IfThenElse(to_b, hn::Sub(bz, pz), hn::Sub(pz, az));
}

// ARB_shadow's LINEAR comparison with CLAMP_TO_EDGE (shadow_sampler.cpp), lane by lane.
HWY_INLINE VF lit(const Light& map, VF s, VF t, VF r) {
  const DF df;
  const DI di;
  const VF w = hn::Set(df, static_cast<float>(map.width)), h = hn::Set(df, static_cast<float>(map.height));
  const VF zero = hn::Zero(df), half = hn::Set(df, 0.5f), one = hn::Set(df, 1.0f);
  const auto coordinate = [&](VF x, VF size) {
    VF u = hn::Mul(x, size);
    u = hn::IfThenElse(hn::Eq(u, u), clamp_of(u, hn::Set(df, -1073741824.0f), hn::Set(df, 1073741824.0f)), zero);
    u = hn::Sub(min_of(u, size), half);
    return max_of(u, zero);
  };
  const VF u = coordinate(s, w), v = coordinate(t, h);
  const VI i0 = hn::ConvertTo(di, hn::Floor(u)), j0 = hn::ConvertTo(di, hn::Floor(v));
  const VF a = hn::Sub(u, hn::ConvertTo(df, i0)), b = hn::Sub(v, hn::ConvertTo(df, j0));
  const VI izero = hn::Zero(di), ione = hn::Set(di, 1);
  const VI wmax = hn::Set(di, map.width - 1), hmax = hn::Set(di, map.height - 1);
  const VI x0 = hn::Min(hn::Max(i0, izero), wmax), x1 = hn::Min(hn::Max(hn::Add(i0, ione), izero), wmax);
  const VI y0 = hn::Min(hn::Max(j0, izero), hmax), y1 = hn::Min(hn::Max(hn::Add(j0, ione), izero), hmax);
  const VI stride = hn::Set(di, map.width);
  const VI row0 = hn::Mul(y0, stride), row1 = hn::Mul(y1, stride);
  const auto pass = [&](VI row, VI x, VF weight) {
    return hn::IfThenElseZero(hn::Le(r, hn::GatherIndex(df, map.depth, hn::Add(row, x))), weight);
  };
  const VF one_a = hn::Sub(one, a);
  const VF top = hn::Add(pass(row0, x0, one_a), pass(row0, x1, a));
  const VF bottom = hn::Add(pass(row1, x0, one_a), pass(row1, x1, a));
  return hn::Add(top, hn::Mul(hn::Sub(bottom, top), b));
}

void MaskBand(Framebuffer& picture, const glm::mat4& unproject, int y0, int y1, std::span<const Light> lights) {
  const DF df;
  const std::size_t lanes = hn::Lanes(df);
  const int width = picture.width(), height = picture.height();
  const std::size_t padded = (static_cast<std::size_t>(width) + lanes - 1) / lanes * lanes + 2;
  // Three rows in turn: the one above, the pixel's and the one below (each clamped to the frame).
  EyeRow rows[3];
  for (EyeRow& row : rows) row.resize(padded);
  int held[3] = {-1, -1, -1};
  const auto row_of = [&](int y) -> const EyeRow& {
    EyeRow& slot = rows[static_cast<std::size_t>(y % 3)];
    if (held[y % 3] != y) {
      unproject_row(picture, unproject, y, slot);
      held[y % 3] = y;
    }
    return slot;
  };
  std::vector<float> mask(padded);
  const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f), no_mask = hn::Set(df, -1.0f);
  for (int y = y0; y < y1; ++y) {
    const EyeRow& up = row_of(std::max(y - 1, 0));
    const EyeRow& below = row_of(std::min(y + 1, height - 1));
    const EyeRow& row = row_of(y);
    const float* depth = picture.depth_row(y);
    HWY_ALIGN float depth_lanes[HWY_MAX_BYTES / sizeof(float)];
    for (int x = 0; x < width; x += static_cast<int>(lanes)) {
      for (std::size_t k = 0; k < lanes; ++k) depth_lanes[k] = depth[std::min(x + static_cast<int>(k), width - 1)];
      const std::size_t i = static_cast<std::size_t>(x) + 1;
      const VF ex = hn::LoadU(df, row.ex.data() + i), ey = hn::LoadU(df, row.ey.data() + i);
      const VF ez = hn::LoadU(df, row.ez.data() + i), ew = hn::LoadU(df, row.ew.data() + i);
      const VF px = hn::LoadU(df, row.px.data() + i), py = hn::LoadU(df, row.py.data() + i);
      const VF pz = hn::LoadU(df, row.pz.data() + i);
      VF ux, uy, uz, vx, vy, vz;
      tangent(hn::LoadU(df, row.px.data() + i - 1), hn::LoadU(df, row.py.data() + i - 1),
              hn::LoadU(df, row.pz.data() + i - 1), px, py, pz, hn::LoadU(df, row.px.data() + i + 1),
              hn::LoadU(df, row.py.data() + i + 1), hn::LoadU(df, row.pz.data() + i + 1), ux, uy, uz);
      tangent(hn::LoadU(df, up.px.data() + i), hn::LoadU(df, up.py.data() + i), hn::LoadU(df, up.pz.data() + i), px, py,
              pz, hn::LoadU(df, below.px.data() + i), hn::LoadU(df, below.py.data() + i),
              hn::LoadU(df, below.pz.data() + i), vx, vy, vz);
      // glm's cross(u, v), turned towards the camera, at the eye's origin.
      VF nx = hn::Sub(hn::Mul(uy, vz), hn::Mul(vy, uz));
      VF ny = hn::Sub(hn::Mul(uz, vx), hn::Mul(vz, ux));
      VF nz = hn::Sub(hn::Mul(ux, vy), hn::Mul(vx, uy));
      const auto away = hn::Gt(dot3(nx, ny, nz, px, py, pz), zero);
      nx = hn::IfThenElse(away, hn::Neg(nx), nx);
      ny = hn::IfThenElse(away, hn::Neg(ny), ny);
      nz = hn::IfThenElse(away, hn::Neg(nz), nz);
      const VF length = hn::Sqrt(dot3(nx, ny, nz, nx, ny, nz));
      const auto faces = hn::Gt(length, zero);
      nx = hn::Div(nx, length);
      ny = hn::Div(ny, length);
      nz = hn::Div(nz, length);
      VF total = zero, hidden = zero;
      for (const Light& light : lights) {
        const VF d =
            dot3(nx, ny, nz, hn::Set(df, light.towards.x), hn::Set(df, light.towards.y), hn::Set(df, light.towards.z));
        const VF part = hn::Mul(hn::Set(df, light.radiance), max_of(d, zero));
        total = hn::Add(total, part);
        if (!light.casts) continue;
        const VF q = dot4(light.planes[3], ex, ey, ez, ew);
        const auto reads = hn::And(hn::Not(hn::Le(part, zero)), hn::Not(hn::Eq(q, zero)));  // NaN reads, as q != 0
        if (hn::AllFalse(df, reads)) continue;
        const VF l =
            lit(light, hn::Div(dot4(light.planes[0], ex, ey, ez, ew), q),
                hn::Div(dot4(light.planes[1], ex, ey, ez, ew), q), hn::Div(dot4(light.planes[2], ex, ey, ez, ew), q));
        hidden = hn::Add(hidden, hn::IfThenElseZero(reads, hn::Mul(part, hn::Sub(one, l))));
      }
      const auto drawn = hn::Lt(hn::Load(df, depth_lanes), one);
      const auto applies = hn::And(hn::And(drawn, faces), hn::And(hn::Gt(total, zero), hn::Not(hn::Le(hidden, zero))));
      const VF value = clamp_of(hn::Sub(one, hn::Div(hidden, total)), zero, one);
      hn::StoreU(hn::IfThenElse(applies, value, no_mask), df, mask.data() + (i - 1));
    }
    RgbaF* colour = picture.colourf_row(y);
    for (int x = 0; x < width; ++x) {
      const float m = mask[static_cast<std::size_t>(x)];
      if (m < 0.0f) continue;
      colour[x].r *= m;
      colour[x].g *= m;
      colour[x].b *= m;
    }
  }
}

}  // namespace
// Exported from the target's namespace for HWY_EXPORT.
void MaskBandEntry(Framebuffer& picture, const glm::mat4& unproject, int y0, int y1, std::span<const Light> lights) {
  MaskBand(picture, unproject, y0, y1, lights);
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::shadow_kernel
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::shadow_kernel {

HWY_EXPORT(MaskBandEntry);

void mask_band(Framebuffer& picture, const glm::mat4& unproject, int y0, int y1, std::span<const Light> lights) {
  HWY_DYNAMIC_DISPATCH(MaskBandEntry)(picture, unproject, y0, y1, lights);
}

}  // namespace urushi::shadow_kernel
#endif
