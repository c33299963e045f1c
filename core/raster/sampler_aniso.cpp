// EXT_texture_filter_anisotropic as llvmpipe 22.3 implements it (docs/fixed_function.md §19): per 2×2 quad, the
// level from the footprint's MINOR axis, then an elliptical weighted average (Heckbert's EWA) of nearest texels
// of that one level, weighted by a Gaussian table. The sums run texel by texel in llvmpipe's order, in float,
// with the same operations, so the same bits on every target; only the loop bookkeeping is ours.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "core/raster/sampler.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/raster/sampler_aniso.cpp"
#include <hwy/foreach_target.h>  // before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace urushi::sampling {
namespace HWY_NAMESPACE {
namespace {

// The ellipse's half bounding box is not bounded by the maximum anisotropy in llvmpipe (see §19); past this
// many texels (a footprint no kiosk view makes) ours stops growing rather than stall the frame.
constexpr float kMaxHalfBox = 2048.0f;
// As in sampler.cpp: coordinates beyond ±2^30 texels cannot be addressed by 32-bit arithmetic.
constexpr float kCoordinateLimit = 1073741824.0f;

// float → int32 as SSE's cvttps2dq does it: truncation, and INT_MIN for NaN and anything out of range, which
// llvmpipe's table lookup then treats as weight 1 (table entry 0), as we must too.
inline std::int32_t trunc_x86(float x) {
  if (x >= -2147483648.0f && x < 2147483648.0f) return static_cast<std::int32_t>(x);
  return INT_MIN;
}

// lp_build_fast_log2: (exponent − 1) + mantissa in [1, 2), read off the bits.
inline float fast_log2(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const float ipart = static_cast<float>(static_cast<std::int32_t>((bits >> 23) & 255u) - 128);
  const std::uint32_t mbits = (bits & 0x007FFFFFu) | 0x3F800000u;
  float mantissa;
  std::memcpy(&mantissa, &mbits, sizeof mantissa);
  return ipart + mantissa;
}

inline bool is_pot(int n) {
  return (n & (n - 1)) == 0;
}

// Nearest addressing of integer texel index i at coordinate i / size, as lp_build_sample_wrap_nearest does it
// (exact integer arithmetic for power-of-two sizes, llvmpipe's float arithmetic otherwise).
template <Wrap wrap>
inline std::int32_t wrap_texel(std::int64_t i, int size, float size_f) {
  if constexpr (wrap == Wrap::kRepeat) {
    if (is_pot(size)) return static_cast<std::int32_t>(i & (size - 1));
    float c = static_cast<float>(i) / size_f;
    c = c - std::floor(c);
    if (c > 0.99999994f) c = 0.99999994f;
    return trunc_x86(c * size_f);
  } else {
    std::int32_t j = is_pot(size) ? static_cast<std::int32_t>(i) : trunc_x86((static_cast<float>(i) / size_f) * size_f);
    return j < 0 ? 0 : (j > size - 1 ? size - 1 : j);
  }
}

template <Texture::Format format>
[[gnu::always_inline]] inline f32x4 texel(const Texture::Level& level, std::size_t offset) {
  if constexpr (format == Texture::Format::kRgba8) {
    const std::int32_t c = static_cast<std::int32_t>(level.texels8[offset]);
    const i32x4 channels = (i32x4{} + c) >> i32x4{0, 8, 16, 24};
    return __builtin_convertvector(channels & 255, f32x4) * (1.0f / 255.0f);
  } else {
    f32x4 p;
    std::memcpy(&p, &level.texelsf[offset], sizeof p);
    return p;
  }
}

// One row of the ellipse's box, texel by texel in llvmpipe's order. may_stop: the rest of the row may be skipped
// once q is 1024 or more and growing (see below); masked: a power-of-two repeating width, addressed by a mask.
template <bool may_stop, bool masked, Wrap ws, Texture::Format format>
[[gnu::always_inline]] inline void aniso_row(const Texture::Level& level, std::size_t row, std::int64_t u0,
                                             std::int64_t u1, float qv, float dq, float ddq, const float* weights,
                                             f32x4& sum, float& den) {
  const float level_w = static_cast<float>(level.width);
  const std::int64_t width_mask = level.width - 1;
  for (std::int64_t u = u0; u <= u1; ++u) {
    const std::int32_t qi = trunc_x86(qv);
    if (qi <= 1023) {
      const float w = weights[(qi < 0 ? 0 : qi) & 1023];
      const std::int32_t i =
          masked ? static_cast<std::int32_t>(u & width_mask) : wrap_texel<ws>(u, level.width, level_w);
      sum = sum + texel<format>(level, row + static_cast<std::size_t>(i)) * w;
      den = den + w;
    }
    qv = qv + dq;
    dq = dq + ddq;
    if constexpr (may_stop)
      if (qv >= 1024.0f && dq > 0.0f) break;
  }
}

template <bool mipmapped, Wrap ws, Wrap wt, Texture::Format format>
void sample_aniso(const Texture& texture, const QuadCoords& q, unsigned mask, QuadTexels& out) {
  const float w0 = static_cast<float>(texture.width()), h0 = static_cast<float>(texture.height());
  const float dsx = (q.s[kQuadRight] - q.s[kQuadRef]) * w0, dsy = (q.s[kQuadOther] - q.s[kQuadRef]) * w0;
  const float dtx = (q.t[kQuadRight] - q.t[kQuadRef]) * h0, dty = (q.t[kQuadOther] - q.t[kQuadRef]) * h0;

  // lp_build_pmin: the level from the shorter of the two derivative vectors. Its clamp by the maximum
  // anisotropy compares pmin² with pmin²·N² and never fires, so N only switches the filter on.
  const float px2 = dsx * dsx + dtx * dtx, py2 = dsy * dsy + dty * dty;
  const float pmin2 = px2 < py2 ? px2 : py2;
  const std::int32_t lod = trunc_x86(fast_log2(pmin2) * 0.5f);
  const int last = texture.level_count() - 1;
  // Without a mipmap filter llvmpipe computes no level of detail: level 0, however large the footprint.
  const int level_index = !mipmapped || lod < 0 ? 0 : (lod > last ? last : lod);
  const Texture::Level& level = texture.level(level_index);

  // The ellipse A·u² + B·u·v + C·v² = F in texels of that level, each axis widened by one texel.
  const float scaling = 1.0f / static_cast<float>(1 << level_index);
  const float ux = dsx * scaling, uy = dsy * scaling, vx = dtx * scaling, vy = dty * scaling;
  float A = (vx * vx + vy * vy) + 1.0f;
  float B = (ux * vx + uy * vy) * -2.0f;
  float C = (ux * ux + uy * uy) + 1.0f;
  const float F = A * C - (B * B) * 0.25f;
  const float d = (0.0f - B * B) + (A * C) * 4.0f;
  float box_u = (2.0f / d) * std::sqrt((d * C) * F);
  float box_v = (2.0f / d) * std::sqrt((A * d) * F);
  if (!(box_u <= kMaxHalfBox)) box_u = kMaxHalfBox;
  if (!(box_v <= kMaxHalfBox)) box_v = kMaxHalfBox;
  // Scaled so that the ellipse's edge is the last entry of the weight table.
  const float form_scale = 1023.0f / F;
  A = A * form_scale;
  B = B * form_scale;
  C = C * form_scale;
  const float ddq = A * 2.0f;

  const float width0 = w0 * scaling, height0 = h0 * scaling;
  const float level_w = static_cast<float>(level.width), level_h = static_cast<float>(level.height);
  const float* weights = aniso_weights();
  const bool pot_width = is_pot(level.width);

  for (int k = 0; k < 4; ++k) {
    if (!(mask & (1u << k))) continue;
    float tex_u = q.s[k] * width0 + -0.5f, tex_v = q.t[k] * height0 + -0.5f;
    if (std::fabs(tex_u) > kCoordinateLimit) tex_u = std::copysign(kCoordinateLimit, tex_u);
    if (std::fabs(tex_v) > kCoordinateLimit) tex_v = std::copysign(kCoordinateLimit, tex_v);
    const std::int32_t u0 = trunc_x86(std::floor(tex_u - box_u)), u1 = trunc_x86(std::ceil(tex_u + box_u));
    const std::int32_t v0 = trunc_x86(std::floor(tex_v - box_v)), v1 = trunc_x86(std::ceil(tex_v + box_v));
    // Heckbert's incremental form: q steps by dq along a row, dq by ddq.
    const float U = static_cast<float>(u0) - tex_u;
    const float dq_base = (U * 2.0f + 1.0f) * A;
    const float q_base = (U * U) * A;
    f32x4 sum{};
    float den = 0.0f;
    // Work llvmpipe spends on texels outside the ellipse and we skip, without changing a bit: rows whose every
    // texel is outside by more than the float sums can err, and the rest of a row once q is 1024 or more and
    // growing (dq > 0 and ddq > 0 keep every later q at least as large; q stays far below 2^31, whose
    // truncation would count again).
    const double Ad = A, Bd = B, Cd = C;
    const double row_minimum = Cd - Bd * Bd / (4.0 * Ad);  // min over u of q in a row, per V²
    const double u_extent = std::max(std::fabs(static_cast<double>(U)), std::fabs(static_cast<double>(U) + (u1 - u0)));
    const double error_per_q = static_cast<double>(u1 - u0 + 4) * 1e-6;
    // q_max grows with |V| and the arithmetic rounds monotonically, so its value at the box's farther edge row
    // bounds every row's: below 2^30 there, every row is bounded. And a row whose row_minimum·V² is at most 1024
    // is never skipped (the error term only lowers it): only the others need q_max.
    const double V_first = static_cast<float>(v0) - tex_v, V_last = static_cast<float>(v1) - tex_v;
    const double v_extent = std::max(std::fabs(V_first), std::fabs(V_last));
    const bool all_bounded =
        Ad * u_extent * u_extent + std::fabs(Bd) * u_extent * v_extent + Cd * v_extent * v_extent < 1073741824.0;
    for (std::int64_t v = v0; v <= v1; ++v) {
      const float V = static_cast<float>(v) - tex_v;
      const double Vd = V;
      bool bounded = all_bounded;
      if (!all_bounded || row_minimum * Vd * Vd > 1024.0) {
        const double q_max = Ad * u_extent * u_extent + std::fabs(Bd) * u_extent * std::fabs(Vd) + Cd * Vd * Vd;
        bounded = q_max < 1073741824.0;
        if (bounded && row_minimum * Vd * Vd - error_per_q * (q_max + 1.0) > 1024.0) continue;
      }
      float dq = V * B + dq_base;
      float qv = (C * V + B * U) * V + q_base;
      const std::size_t row =
          static_cast<std::size_t>(wrap_texel<wt>(v, level.height, level_h)) * static_cast<std::size_t>(level.width);
      // The loop's invariants (may it stop early, is the width a power of two) chosen once a row, not per texel.
      const bool may_stop = bounded && ddq > 0.0f;
      if (ws == Wrap::kRepeat && pot_width) {
        if (may_stop)
          aniso_row<true, true, ws, format>(level, row, u0, u1, qv, dq, ddq, weights, sum, den);
        else
          aniso_row<false, true, ws, format>(level, row, u0, u1, qv, dq, ddq, weights, sum, den);
      } else if (may_stop) {
        aniso_row<true, false, ws, format>(level, row, u0, u1, qv, dq, ddq, weights, sum, den);
      } else {
        aniso_row<false, false, ws, format>(level, row, u0, u1, qv, dq, ddq, weights, sum, den);
      }
    }
    f32x4 c;
    if (den != 0.0f) {
      c = sum / den;
    } else {  // no texel inside the ellipse (not seen in practice): the nearest one
      const std::int64_t u = trunc_x86(std::floor(tex_u + 0.5f)), v = trunc_x86(std::floor(tex_v + 0.5f));
      c = texel<format>(level, static_cast<std::size_t>(wrap_texel<wt>(v, level.height, level_h)) *
                                       static_cast<std::size_t>(level.width) +
                                   static_cast<std::size_t>(wrap_texel<ws>(u, level.width, level_w)));
    }
    out.r[k] = c[0];
    out.g[k] = c[1];
    out.b[k] = c[2];
    out.a[k] = c[3];
  }
}

template <bool mipmapped, Wrap ws, Wrap wt>
SampleQuadFn by_format(Texture::Format format) {
  return format == Texture::Format::kRgba8 ? &sample_aniso<mipmapped, ws, wt, Texture::Format::kRgba8>
                                           : &sample_aniso<mipmapped, ws, wt, Texture::Format::kRgbaF>;
}

template <bool mipmapped>
SampleQuadFn by_wrap(Texture::Format format, Wrap wrap_s, Wrap wrap_t) {
  if (wrap_s == Wrap::kRepeat)
    return wrap_t == Wrap::kRepeat ? by_format<mipmapped, Wrap::kRepeat, Wrap::kRepeat>(format)
                                   : by_format<mipmapped, Wrap::kRepeat, Wrap::kClampToEdge>(format);
  return wrap_t == Wrap::kRepeat ? by_format<mipmapped, Wrap::kClampToEdge, Wrap::kRepeat>(format)
                                 : by_format<mipmapped, Wrap::kClampToEdge, Wrap::kClampToEdge>(format);
}

}  // namespace

SampleQuadFn SelectAnisoSampler(Texture::Format format, bool mipmapped, Wrap wrap_s, Wrap wrap_t) {
  return mipmapped ? by_wrap<true>(format, wrap_s, wrap_t) : by_wrap<false>(format, wrap_s, wrap_t);
}

}  // namespace HWY_NAMESPACE
}  // namespace urushi::sampling
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace urushi::sampling {

HWY_EXPORT(SelectAnisoSampler);

namespace {

// e^x for x in [−2, 0] with additions and multiplications only (a series for x/1024, squared ten times), so the
// same double on every processor, within 1e-13 of e^x. Rounded to float it differs from glibc's expf in 2 of the
// 1024 entries, by one ulp, and printed to six decimals in none.
double portable_exp(double x) {
  const double y = x / 1024.0;
  double sum = 1.0, term = 1.0;
  for (int n = 1; n <= 12; ++n) {
    term = term * (y / n);
    sum = sum + term;
  }
  for (int k = 0; k < 10; ++k) sum = sum * sum;
  return sum;
}

}  // namespace

// llvmpipe's table holds expf(−2·i/1023) as printed with six decimals (lp_bld_sample.c); made the same way (the
// printing and reading are correctly rounded in glibc), without the platform's expf.
const float* aniso_weights() {
  static const struct Table {
    Table() {
      for (int i = 0; i < kAnisoWeights; ++i) {
        const float r2 = static_cast<float>(i) / static_cast<float>(kAnisoWeights - 1);
        const float weight = static_cast<float>(portable_exp(static_cast<double>(-2.0f * r2)));
        char text[32];
        std::snprintf(text, sizeof text, "%f", static_cast<double>(weight));
        w[i] = std::strtof(text, nullptr);
      }
    }
    float w[kAnisoWeights];
  } table;
  return table.w;
}

SampleQuadFn select_aniso_sampler(const Texture& texture, Filter filter, Wrap wrap_s, Wrap wrap_t) {
  const bool mipmapped = filter == Filter::kLinearMipmapLinear && texture.level_count() > 1;
  return HWY_DYNAMIC_DISPATCH(SelectAnisoSampler)(texture.format(), mipmapped, wrap_s, wrap_t);
}

}  // namespace urushi::sampling
#endif
