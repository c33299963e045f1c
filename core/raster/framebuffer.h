// The colour and depth buffers a draw renders into. Rows run bottom-up as in OpenGL window coordinates (row 0 is
// the bottom of the picture); to_image() returns the usual top-down picture. Colour is RGBA8 (what a kiosk shows)
// or RGBA32F (sphere maps accumulated light by light, paper §3.3, without clamping). Depth is a 32-bit float in
// [0, 1], at least the 24 bits of precision GL asks for.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image/image.h"

namespace urushi {

class Framebuffer {
 public:
  enum class Format : std::uint8_t { kRgba8, kRgbaF };

  Framebuffer() = default;
  Framebuffer(int width, int height, Format format = Format::kRgba8);

  int width() const { return width_; }
  int height() const { return height_; }
  Format format() const { return format_; }

  void clear_colour(const RgbaF& colour);  // RGBA8 targets store round_half_even(c·255), clamped
  void clear_depth(float depth = 1.0f);
  // The same for rows [y0, y1) only, so that threads can share a clear.
  void clear_rows(int y0, int y1, const RgbaF& colour, float depth);
  // The same for the pixels [x0, x1] × [y0, y1], inclusive: one tile.
  void clear_rect(int x0, int y0, int x1, int y1, const RgbaF& colour, float depth);

  // RGBA8 texels packed little-endian (r in the low byte).
  std::uint32_t* colour8_row(int y) { return &colour8_[static_cast<std::size_t>(y) * width_]; }
  RgbaF* colourf_row(int y) { return &colourf_[static_cast<std::size_t>(y) * width_]; }
  float* depth_row(int y) { return &depth_[static_cast<std::size_t>(y) * width_]; }
  const std::uint32_t* colour8_row(int y) const { return &colour8_[static_cast<std::size_t>(y) * width_]; }
  const RgbaF* colourf_row(int y) const { return &colourf_[static_cast<std::size_t>(y) * width_]; }
  const float* depth_row(int y) const { return &depth_[static_cast<std::size_t>(y) * width_]; }

  ImageRgba8 to_image() const;    // float targets: round_half_even(clamp(c)·255)
  ImageRgbaF to_image_f() const;  // 8-bit targets: c/255

 private:
  int width_ = 0;
  int height_ = 0;
  Format format_ = Format::kRgba8;
  std::vector<std::uint32_t> colour8_;
  std::vector<RgbaF> colourf_;
  std::vector<float> depth_;
};

}  // namespace urushi
