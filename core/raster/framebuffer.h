// The colour and depth buffers a draw renders into. Rows run bottom-up as in OpenGL window coordinates (row 0 is
// the bottom of the picture); to_image() returns the usual top-down picture. Colour is RGBA8 (what a kiosk shows)
// or RGBA32F (sphere maps accumulated light by light, paper §3.3, without clamping). Depth is a 32-bit float in
// [0, 1], at least the 24 bits of precision GL asks for.
//
// A multisampled framebuffer (ARB_multisample, 4 samples at llvmpipe's positions: docs/fixed_function.md §17)
// keeps one single-sample plane per sample, each a whole colour and depth buffer: the tile passes draw sample s
// into plane s with the same kernels as a single-sample target, and resolve() averages the planes as
// glBlitFramebuffer from a multisampled FBO does in llvmpipe. Its own rows are empty; read it through resolve().
//
// The 8-bit stencil buffer (docs/fixed_function.md §21) is one more plane per sample, made on first use: until a
// draw tests the stencil (or ensure_stencil is called), a clear only remembers its value, so frames that never
// use a stencil neither hold nor clear one; when it is made, it holds the last value cleared to.
#pragma once

#include <cstdint>
#include <vector>

#include "core/image/image.h"

namespace urushi {

class Framebuffer {
 public:
  enum class Format : std::uint8_t { kRgba8, kRgbaF };

  Framebuffer() = default;
  // `samples` is 1 or kMaxSamples (4); is_sample_count says which counts are supported.
  Framebuffer(int width, int height, Format format = Format::kRgba8, int samples = 1);

  static constexpr int kMaxSamples = 4;
  static bool is_sample_count(int samples) { return samples == 1 || samples == kMaxSamples; }

  int width() const { return width_; }
  int height() const { return height_; }
  Format format() const { return format_; }
  int samples() const { return samples_; }
  // Sample s's plane of a multisampled framebuffer: a single-sample framebuffer of the same size and format.
  Framebuffer& sample_plane(int s) { return planes_[static_cast<std::size_t>(s)]; }
  const Framebuffer& sample_plane(int s) const { return planes_[static_cast<std::size_t>(s)]; }
  // The box-filtered single-sample picture: per channel the mean of the samples, (((s0 + s1) + s2) + s3)·¼ in
  // float, converted back to unorm8 by round-half-even for RGBA8 targets. A single-sample framebuffer is copied.
  Framebuffer resolve() const;
  void resolve_into(Framebuffer& out) const;  // the same into `out`, made single-sample of this size if it is not
  // Rows [y0, y1) only, into an `out` of this size and format with one sample, so that threads share a resolve.
  void resolve_rows(int y0, int y1, Framebuffer& out) const;
  bool is_resolve_target_of(const Framebuffer& source) const {
    return width_ == source.width_ && height_ == source.height_ && format_ == source.format_ && samples_ == 1;
  }

  void clear_colour(const RgbaF& colour);  // RGBA8 targets store round_half_even(c·255), clamped
  void clear_depth(float depth = 1.0f);
  // The same for rows [y0, y1) only, so that threads can share a clear.
  void clear_rows(int y0, int y1, const RgbaF& colour, float depth);
  // The same for the pixels [x0, x1] × [y0, y1], inclusive: one tile.
  void clear_rect(int x0, int y0, int x1, int y1, const RgbaF& colour, float depth);

  // The stencil plane: whether it exists, and making it (filled with the last clear value; on every sample
  // plane). The rasterizer makes it before its threads start; callers that touch it from threads do the same.
  bool has_stencil() const { return planes_.empty() ? !stencil_.empty() : planes_[0].has_stencil(); }
  void ensure_stencil();
  // glClear of the stencil: fills the plane if it exists, and is the value a plane made later starts with.
  void clear_stencil(std::uint8_t value = 0);
  // Rows [y0, y1) or the pixels [x0, x1] × [y0, y1] of an existing plane only, for threads sharing a clear.
  void clear_stencil_rows(int y0, int y1, std::uint8_t value);
  void clear_stencil_rect(int x0, int y0, int x1, int y1, std::uint8_t value);
  std::uint8_t stencil_clear_value() const { return stencil_clear_; }
  // A single-sample framebuffer's stencil row; the non-const form makes the plane first if it has none (not
  // while other threads use this framebuffer), the const form requires has_stencil().
  std::uint8_t* stencil_row(int y) {
    if (stencil_.empty()) ensure_stencil();
    return &stencil_[static_cast<std::size_t>(y) * width_];
  }
  const std::uint8_t* stencil_row(int y) const { return &stencil_[static_cast<std::size_t>(y) * width_]; }

  // RGBA8 texels packed little-endian (r in the low byte).
  std::uint32_t* colour8_row(int y) { return &colour8_[static_cast<std::size_t>(y) * width_]; }
  RgbaF* colourf_row(int y) { return &colourf_[static_cast<std::size_t>(y) * width_]; }
  float* depth_row(int y) { return &depth_[static_cast<std::size_t>(y) * width_]; }
  const std::uint32_t* colour8_row(int y) const { return &colour8_[static_cast<std::size_t>(y) * width_]; }
  const RgbaF* colourf_row(int y) const { return &colourf_[static_cast<std::size_t>(y) * width_]; }
  const float* depth_row(int y) const { return &depth_[static_cast<std::size_t>(y) * width_]; }

  // Multisampled framebuffers are resolved first.
  ImageRgba8 to_image() const;    // float targets: round_half_even(clamp(c)·255)
  ImageRgbaF to_image_f() const;  // 8-bit targets: c/255

 private:
  int width_ = 0;
  int height_ = 0;
  Format format_ = Format::kRgba8;
  int samples_ = 1;
  std::vector<Framebuffer> planes_;  // samples_ > 1 only
  std::vector<std::uint32_t> colour8_;
  std::vector<RgbaF> colourf_;
  std::vector<float> depth_;
  std::vector<std::uint8_t> stencil_;  // empty until first used (single-sample planes only)
  std::uint8_t stencil_clear_ = 0;
};

}  // namespace urushi
