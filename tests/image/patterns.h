// The pictures inside the committed fixtures, as code: make_fixtures.cpp writes them and the tests compare
// what the readers return against the same functions, so a fixture and its expectation cannot drift apart.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image/image.h"

namespace urushi::fixtures {

// 8x8 RGBA checker of 2x2 cells, light opaque and dark translucent, with a pure red marker in the top-right
// pixel so that a reader flipping rows or columns fails.
inline ImageRgba8 checker_pattern() {
  ImageRgba8 image(8, 8);
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      bool dark = (x / 2 + y / 2) % 2 != 0;
      image.at(x, y) = dark ? Rgba8{32, 64, 128, 200} : Rgba8{240, 230, 220, 255};
    }
  }
  image.at(7, 0) = {255, 0, 0, 255};
  return image;
}

// 16x16 smooth gradient for gradient.jpg: red grows to the right, green downwards.
inline ImageRgba8 gradient_pattern() {
  ImageRgba8 image(16, 16);
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      image.at(x, y) = {static_cast<std::uint8_t>(x * 16 + 8), static_cast<std::uint8_t>(y * 16 + 8), 128, 255};
    }
  }
  return image;
}

// The exposure time stored in gradient.jpg's EXIF block.
inline constexpr double kGradientExposureTime = 1.0 / 125.0;

// 8x8 grey ramp for gray.jpg: value depends on x only.
inline std::uint8_t gray_ramp(int x) {
  return static_cast<std::uint8_t>(x * 32 + 16);
}

// cmyk.jpg: 8x8, quadrants red (top left), green (top right), blue (bottom left), white (bottom right).
inline Rgba8 cmyk_quadrant_colour(int x, int y) {
  if (y < 4) return x < 4 ? Rgba8{255, 0, 0, 255} : Rgba8{0, 255, 0, 255};
  return x < 4 ? Rgba8{0, 0, 255, 255} : Rgba8{255, 255, 255, 255};
}

// 4x4 HDR values for radiance.exr, all exactly representable as half: negatives, above 1, the largest half,
// the smallest normal and subnormal halves, and zero.
inline ImageRgbaF radiance_pattern() {
  const float values[] = {0.0f,     0.5f,     1.0f,     2.0f,       100.0f,  -0.25f, -3.5f,    65504.0f,
                          0x1p-10f, 0x1p-14f, 0x1p-24f, 0x555p-12f, 1024.0f, 12.5f,  -0x1p-7f, 7.0f};
  ImageRgbaF image(4, 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) {
      int i = y * 4 + x;
      image.at(x, y) = {values[i], values[(i + 5) % 16], values[(i + 11) % 16], i % 4 == 3 ? 0.5f : 1.0f};
    }
  }
  return image;
}

// A TIFF structure as found after "Exif\0\0" in a JPEG's APP1 segment, holding ExposureTime
// numerator/denominator either in an Exif sub-IFD (as cameras write it) or directly in IFD0.
inline std::vector<std::byte> exif_tiff(bool little_endian, std::uint32_t numerator, std::uint32_t denominator,
                                        bool in_exif_ifd = true) {
  std::vector<std::byte> out;
  auto put = [&](std::uint32_t value, int size) {
    for (int i = 0; i < size; ++i) {
      int shift = 8 * (little_endian ? i : size - 1 - i);
      out.push_back(static_cast<std::byte>((value >> shift) & 0xff));
    }
  };
  auto entry = [&](std::uint32_t tag, std::uint32_t type, std::uint32_t value) {
    put(tag, 2), put(type, 2), put(1, 4), put(value, 4);
  };
  out.push_back(static_cast<std::byte>(little_endian ? 'I' : 'M'));
  out.push_back(out.back());
  put(42, 2);
  put(8, 4);  // IFD0 right after the header
  if (in_exif_ifd) {
    put(1, 2), entry(0x8769, 4, 26), put(0, 4);  // IFD0 at 8: pointer to the Exif IFD at 26
    put(1, 2), entry(0x829A, 5, 44), put(0, 4);  // Exif IFD at 26: ExposureTime at 44
  } else {
    put(1, 2), entry(0x829A, 5, 26), put(0, 4);  // IFD0 at 8: ExposureTime at 26
  }
  put(numerator, 4), put(denominator, 4);
  return out;
}

}  // namespace urushi::fixtures
