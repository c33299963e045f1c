// From the frame's linear radiance to the 8-bit picture a kiosk screen shows: exposure, a tone-mapping curve and
// the sRGB encoding, in that order. The kiosk renders in float (metal, urushi and the coat's highlights add up
// far above 1: a gold highlight is tens of times the urushi's diffuse radiance), so the curve, not a clamp,
// decides how highlights roll off.
//
// The three steps compose into one function of each channel's value, which the mapper tabulates once per
// exposure and curve: indexed by the float's top 18 bits (sign, exponent and 9 mantissa bits: intervals 2^−9
// wide relative to the value), evaluated at each interval's centre in double. The table is 128 KB, one lookup
// per channel; the error is under 0.15 of a code beyond the rounding (the steepest part of ACES after sRGB moves
// ~65 codes per unit of ln x, and a centre is at most 2^−10 of ln x from any value of its interval).
#pragma once

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "core/base/result.h"
#include "core/base/thread_pool.h"
#include "core/image/image.h"

namespace urushi {

class Framebuffer;

enum class ToneCurve : std::uint8_t {
  kClamp,     // none: exposure, then clip at 1 (what an 8-bit pipeline does)
  kReinhard,  // x / (1 + x)
  kAces,      // Narkowicz's fit of the ACES filmic curve: a toe, a long shoulder, white at ~16× mid-grey
};

// "none", "reinhard" or "aces"; the error names `where`.
Result<ToneCurve> parse_tone_curve(const std::string& where, const std::string& name);
const char* tone_curve_name(ToneCurve curve);

// The curve alone, on linear values after exposure: [0, ∞) → [0, 1].
double apply_tone_curve(ToneCurve curve, double x);

class ToneMapper {
 public:
  ToneMapper(float exposure_ev = 0.0f, ToneCurve curve = ToneCurve::kAces);

  float exposure_ev() const { return exposure_ev_; }
  ToneCurve curve() const { return curve_; }

  // One channel value (linear radiance) to its 8-bit sRGB code.
  std::uint8_t code(float linear) const {
    if (!(linear > 0.0f)) return 0;  // also NaN
    return table_[std::bit_cast<std::uint32_t>(linear) >> kShift];
  }
  // code() of the red, green and blue of `width` pixels; alpha 255.
  void map_row(const RgbaF* in, Rgba8* out, int width) const;

  // The float framebuffer (rows bottom-up, as GL stores them) as a top-down opaque picture, in bands of rows on
  // the pool. `out` is resized if needed.
  void apply(const Framebuffer& frame, ImageRgba8& out, ThreadPool& pool) const;
  // A top-down radiance picture (the ray tracers'), alpha dropped.
  ImageRgba8 apply(const ImageRgbaF& radiance) const;

 private:
  static constexpr int kShift = 14;
  float exposure_ev_;
  ToneCurve curve_;
  static constexpr std::uint32_t kKeys = std::uint32_t{1} << (31 - kShift);  // every positive float's key
  std::vector<std::uint8_t> table_;  // kKeys codes, then a 0 that map_row reads for values code() maps to 0
};

}  // namespace urushi
