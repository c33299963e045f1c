// How different two colours look: CIELAB and the CIEDE2000 colour difference (CIE 142-2001; the formulas as
// Sharma, Wu & Dalal 2005 state them, with their notes on hue-angle wrap-around and the mean hue), for
// comparing renderings as a viewer would — the kiosk's sphere-map approximation against the ray-traced truth.
// ΔE00 ≈ 1 is a just-noticeable difference side by side; above ~5 two colours read as different.
//
// Pictures are 8-bit sRGB (IEC 61966-2-1, D65). XYZ uses the sRGB primaries' matrix and the D65 white
// (0.95047, 1, 1.08883), Y = 1 for code 255 white.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "core/image/image.h"

namespace urushi {

struct Lab {
  double l = 0, a = 0, b = 0;
};

Lab linear_srgb_to_lab(const glm::dvec3& linear_rgb);
Lab srgb8_to_lab(Rgba8 code);

// CIEDE2000 with the reference conditions' parametric factors kL = kC = kH = 1.
double ciede2000(const Lab& x, const Lab& y);

// ΔE00 per pixel of two pictures (alpha ignored), row-major as the images store them; empty if their sizes
// differ.
std::vector<float> ciede2000_map(const ImageRgba8& a, const ImageRgba8& b);

}  // namespace urushi
