#include "core/raster/framebuffer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "core/base/simd.h"
#include "core/image/colour.h"

namespace urushi {
namespace {

std::uint32_t pack(const RgbaF& c) {
  return std::uint32_t{float_to_unorm8(c.r)} | (std::uint32_t{float_to_unorm8(c.g)} << 8) |
         (std::uint32_t{float_to_unorm8(c.b)} << 16) | (std::uint32_t{float_to_unorm8(c.a)} << 24);
}

// std::fill of RgbaF stores its four floats one by one; one 16-byte store a pixel (a float target is cleared every
// time a sphere map is remade).
void fill_rgbaf(RgbaF* first, RgbaF* last, const RgbaF& c) {
  static_assert(sizeof(RgbaF) == sizeof(simd::f32x4));
  const simd::f32x4 v{c.r, c.g, c.b, c.a};
  for (; first != last; ++first) std::memcpy(&first->r, &v, sizeof v);  // RgbaF is four packed floats
}

}  // namespace

Framebuffer::Framebuffer(int width, int height, Format format, int samples)
    : width_(width), height_(height), format_(format), samples_(samples == kMaxSamples ? kMaxSamples : 1) {
  if (samples_ > 1) {
    planes_.reserve(static_cast<std::size_t>(samples_));
    for (int s = 0; s < samples_; ++s) planes_.emplace_back(width, height, format);
    return;
  }
  std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (format == Format::kRgba8)
    colour8_.assign(n, 0);
  else
    colourf_.assign(n, RgbaF{0, 0, 0, 0});
  depth_.assign(n, 1.0f);
}

void Framebuffer::clear_colour(const RgbaF& c) {
  for (Framebuffer& plane : planes_) plane.clear_colour(c);
  if (format_ == Format::kRgba8)
    std::fill(colour8_.begin(), colour8_.end(), pack(c));
  else
    std::fill(colourf_.begin(), colourf_.end(), c);
}

void Framebuffer::clear_depth(float depth) {
  for (Framebuffer& plane : planes_) plane.clear_depth(depth);
  std::fill(depth_.begin(), depth_.end(), depth);
}

void Framebuffer::ensure_stencil() {
  for (Framebuffer& plane : planes_) plane.ensure_stencil();
  if (planes_.empty() && stencil_.empty())
    stencil_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), stencil_clear_);
}

void Framebuffer::clear_stencil(std::uint8_t value) {
  for (Framebuffer& plane : planes_) plane.clear_stencil(value);
  stencil_clear_ = value;
  std::fill(stencil_.begin(), stencil_.end(), value);
}

void Framebuffer::clear_stencil_rows(int y0, int y1, std::uint8_t value) {
  for (Framebuffer& plane : planes_) plane.clear_stencil_rows(y0, y1, value);
  if (stencil_.empty()) return;
  std::fill(stencil_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y0) * width_),
            stencil_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(y1) * width_), value);
}

void Framebuffer::clear_stencil_rect(int x0, int y0, int x1, int y1, std::uint8_t value) {
  for (Framebuffer& plane : planes_) plane.clear_stencil_rect(x0, y0, x1, y1, value);
  if (stencil_.empty()) return;
  for (int y = y0; y <= y1; ++y) std::fill(stencil_row(y) + x0, stencil_row(y) + x1 + 1, value);
}

void Framebuffer::clear_rows(int y0, int y1, const RgbaF& c, float depth) {
  if (!planes_.empty()) {
    for (Framebuffer& plane : planes_) plane.clear_rows(y0, y1, c, depth);
    return;
  }
  const std::size_t begin = static_cast<std::size_t>(y0) * width_, end = static_cast<std::size_t>(y1) * width_;
  if (format_ == Format::kRgba8) {
    std::fill(colour8_.begin() + static_cast<std::ptrdiff_t>(begin),
              colour8_.begin() + static_cast<std::ptrdiff_t>(end), pack(c));
  } else {
    std::fill(colourf_.begin() + static_cast<std::ptrdiff_t>(begin),
              colourf_.begin() + static_cast<std::ptrdiff_t>(end), c);
  }
  std::fill(depth_.begin() + static_cast<std::ptrdiff_t>(begin), depth_.begin() + static_cast<std::ptrdiff_t>(end),
            depth);
}

void Framebuffer::clear_rect(int x0, int y0, int x1, int y1, const RgbaF& c, float depth) {
  if (!planes_.empty()) {
    for (Framebuffer& plane : planes_) plane.clear_rect(x0, y0, x1, y1, c, depth);
    return;
  }
  const std::uint32_t packed = pack(c);
  for (int y = y0; y <= y1; ++y) {
    if (format_ == Format::kRgba8)
      std::fill(colour8_row(y) + x0, colour8_row(y) + x1 + 1, packed);
    else
      fill_rgbaf(colourf_row(y) + x0, colourf_row(y) + x1 + 1, c);
    std::fill(depth_row(y) + x0, depth_row(y) + x1 + 1, depth);
  }
}

Framebuffer Framebuffer::resolve() const {
  Framebuffer out;
  resolve_into(out);
  return out;
}

void Framebuffer::resolve_into(Framebuffer& out) const {
  if (!out.is_resolve_target_of(*this)) out = Framebuffer(width_, height_, format_);
  resolve_rows(0, height_, out);
}

void Framebuffer::resolve_rows(int y0, int y1, Framebuffer& out) const {
  const std::size_t begin = static_cast<std::size_t>(y0) * static_cast<std::size_t>(width_);
  const std::size_t end = static_cast<std::size_t>(y1) * static_cast<std::size_t>(width_);
  if (planes_.empty()) {
    if (format_ == Format::kRgba8)
      std::copy(colour8_.begin() + static_cast<std::ptrdiff_t>(begin),
                colour8_.begin() + static_cast<std::ptrdiff_t>(end),
                out.colour8_.begin() + static_cast<std::ptrdiff_t>(begin));
    else
      std::copy(colourf_.begin() + static_cast<std::ptrdiff_t>(begin),
                colourf_.begin() + static_cast<std::ptrdiff_t>(end),
                out.colourf_.begin() + static_cast<std::ptrdiff_t>(begin));
  } else if (format_ == Format::kRgba8) {
    // unorm8 / 255 as a table (the same floats as the division), four channels a vector; where a pixel's
    // samples agree (inside a surface) the mean is the sample itself: 4·(c/255)·¼·255 rounds back to c.
    static const std::array<float, 256> unorm = [] {
      std::array<float, 256> t{};
      for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = static_cast<float>(i) / 255.0f;
      return t;
    }();
    auto channels = [&](std::uint32_t p) {
      return simd::f32x4{unorm[p & 255u], unorm[(p >> 8) & 255u], unorm[(p >> 16) & 255u], unorm[p >> 24]};
    };
    const float weight = 1.0f / static_cast<float>(samples_);
    std::array<const std::uint32_t*, kMaxSamples> in{};
    for (int k = 0; k < samples_; ++k)
      in[static_cast<std::size_t>(k)] = planes_[static_cast<std::size_t>(k)].colour8_.data();
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t first = in[0][i];
      bool agree = true;
      for (int k = 1; k < samples_; ++k) agree &= in[static_cast<std::size_t>(k)][i] == first;
      if (agree) {
        out.colour8_[i] = first;
        continue;
      }
      simd::f32x4 sum = channels(first);
      for (int k = 1; k < samples_; ++k) sum += channels(in[static_cast<std::size_t>(k)][i]);
      const simd::u32x4 c =
          reinterpret_cast<simd::u32x4>(simd::round_to_int(simd::clamp(sum * weight, 0.0f, 1.0f) * 255.0f));
      out.colour8_[i] = c[0] | (c[1] << 8) | (c[2] << 16) | (c[3] << 24);
    }
  } else {
    const float weight = 1.0f / static_cast<float>(samples_);
    for (std::size_t i = begin; i < end; ++i) {
      simd::f32x4 sum{0, 0, 0, 0};
      for (const Framebuffer& plane : planes_) {
        simd::f32x4 v;
        std::memcpy(&v, &plane.colourf_[i].r, sizeof v);  // RgbaF is four packed floats
        sum += v;
      }
      sum *= weight;
      std::memcpy(&out.colourf_[i].r, &sum, sizeof sum);
    }
  }
  const std::vector<float>& depth = planes_.empty() ? depth_ : planes_[0].depth_;
  std::copy(depth.begin() + static_cast<std::ptrdiff_t>(begin), depth.begin() + static_cast<std::ptrdiff_t>(end),
            out.depth_.begin() + static_cast<std::ptrdiff_t>(begin));
}

ImageRgba8 Framebuffer::to_image() const {
  if (!planes_.empty()) return resolve().to_image();
  ImageRgba8 image(width_, height_);
  for (int y = 0; y < height_; ++y) {
    auto dst = image.row(height_ - 1 - y);
    for (int x = 0; x < width_; ++x) {
      if (format_ == Format::kRgba8) {
        std::uint32_t p = colour8_row(y)[x];
        dst[static_cast<std::size_t>(x)] =
            Rgba8{static_cast<std::uint8_t>(p), static_cast<std::uint8_t>(p >> 8), static_cast<std::uint8_t>(p >> 16),
                  static_cast<std::uint8_t>(p >> 24)};
      } else {
        const RgbaF& p = colourf_row(y)[x];
        dst[static_cast<std::size_t>(x)] =
            Rgba8{float_to_unorm8(p.r), float_to_unorm8(p.g), float_to_unorm8(p.b), float_to_unorm8(p.a)};
      }
    }
  }
  return image;
}

ImageRgbaF Framebuffer::to_image_f() const {
  if (!planes_.empty()) return resolve().to_image_f();
  ImageRgbaF image(width_, height_);
  for (int y = 0; y < height_; ++y) {
    auto dst = image.row(height_ - 1 - y);
    for (int x = 0; x < width_; ++x) {
      if (format_ == Format::kRgbaF) {
        dst[static_cast<std::size_t>(x)] = colourf_row(y)[x];
      } else {
        std::uint32_t p = colour8_row(y)[x];
        auto c = [&](int shift) { return static_cast<float>((p >> shift) & 255u) / 255.0f; };
        dst[static_cast<std::size_t>(x)] = RgbaF{c(0), c(8), c(16), c(24)};
      }
    }
  }
  return image;
}

}  // namespace urushi
