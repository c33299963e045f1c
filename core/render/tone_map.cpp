#include "core/render/tone_map.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/base/simd.h"
#include "core/image/colour.h"
#include "core/raster/framebuffer.h"

namespace urushi {

Result<ToneCurve> parse_tone_curve(const std::string& where, const std::string& name) {
  if (name == "none" || name == "clamp") return ToneCurve::kClamp;
  if (name == "reinhard") return ToneCurve::kReinhard;
  if (name == "aces") return ToneCurve::kAces;
  return Error{where + ": unknown tone curve '" + name + "' (expected none, reinhard or aces)"};
}

const char* tone_curve_name(ToneCurve curve) {
  switch (curve) {
    case ToneCurve::kClamp:
      return "none";
    case ToneCurve::kReinhard:
      return "reinhard";
    case ToneCurve::kAces:
      return "aces";
  }
  return "none";
}

double apply_tone_curve(ToneCurve curve, double x) {
  if (!(x > 0.0)) return 0.0;  // also NaN
  switch (curve) {
    case ToneCurve::kClamp:
      return std::min(1.0, x);
    case ToneCurve::kReinhard:
      return std::isinf(x) ? 1.0 : x / (1.0 + x);
    case ToneCurve::kAces: {
      // Narkowicz 2015, "ACES Filmic Tone Mapping Curve".
      const double a = 2.51, b = 0.03, c = 2.43, d = 0.59, e = 0.14;
      if (x > 1e9) return 1.0;  // its limit a/c > 1, clipped; and x² would overflow for huge x
      return std::clamp(x * (a * x + b) / (x * (c * x + d) + e), 0.0, 1.0);
    }
  }
  return std::min(1.0, x);
}

ToneMapper::ToneMapper(float exposure_ev, ToneCurve curve)
    : exposure_ev_(exposure_ev), curve_(curve), table_(std::size_t{kKeys} + 1, 0) {
  const double scale = std::exp2(static_cast<double>(exposure_ev));
  const std::uint32_t infinity = std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity()) >> kShift;
  for (std::uint32_t key = 0; key < kKeys; ++key) {
    if (key >= infinity) {  // +∞ (NaN never gets here: code() returns 0 for it)
      table_[key] = linear_to_srgb8(static_cast<float>(apply_tone_curve(curve, std::numeric_limits<double>::max())));
      continue;
    }
    const double lower = static_cast<double>(std::bit_cast<float>(key << kShift));
    const double upper = static_cast<double>(std::bit_cast<float>(((key + 1) << kShift) - 1));
    const double centre = 0.5 * (lower + upper);
    table_[key] = linear_to_srgb8(static_cast<float>(apply_tone_curve(curve, scale * centre)));
  }
}

void ToneMapper::map_row(const RgbaF* in, Rgba8* out, int width) const {
  using simd::u32x4;
  // A pixel's three keys in one vector: the float's bits shifted, or kKeys (a 0) where code() returns 0.
  const u32x4 zero_key = u32x4{} + kKeys;
  for (int x = 0; x < width; ++x) {
    simd::f32x4 v;
    std::memcpy(&v, &in[x].r, sizeof v);                       // four packed floats
    const u32x4 positive = reinterpret_cast<u32x4>(v > 0.0f);  // false for NaN
    const u32x4 keys = ((reinterpret_cast<u32x4>(v) >> kShift) & positive) | (zero_key & ~positive);
    out[x] = {table_[keys[0]], table_[keys[1]], table_[keys[2]], 255};
  }
}

void ToneMapper::apply(const Framebuffer& frame, ImageRgba8& out, ThreadPool& pool) const {
  const int width = frame.width(), height = frame.height();
  if (out.width() != width || out.height() != height) out = ImageRgba8(width, height);
  constexpr int kBand = 16;
  // Bands in the framebuffer's row order (bottom-up), as the rasterizer's clear and tiles run: the thread
  // pool gives each thread the same share of every loop, so a thread tone-maps the rows it drew and finds
  // them in its own cache.
  pool.parallel_for(static_cast<std::size_t>((height + kBand - 1) / kBand), [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBand, y1 = std::min(height, y0 + kBand);
    for (int y = y0; y < y1; ++y) map_row(frame.colourf_row(y), &out.at(0, height - 1 - y), width);
  });
}

ImageRgba8 ToneMapper::apply(const ImageRgbaF& radiance) const {
  ImageRgba8 out(radiance.width(), radiance.height());
  for (int y = 0; y < radiance.height(); ++y) map_row(&radiance.at(0, y), &out.at(0, y), radiance.width());
  return out;
}

}  // namespace urushi
