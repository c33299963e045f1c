// In-memory pictures: a dense, row-major array of pixels with row 0 at the TOP, the order PNG, JPEG and
// OpenEXR store rows in, so loaders and writers copy rows straight through and nothing is flipped by
// accident. Renderers that think bottom-up (OpenGL conventions) call flipped_vertically() once, explicitly.
// Pixels are plain aggregates so an Image is a std::vector underneath and can be handed to C libraries as
// bytes. Sizes are checked where they come from outside (files), not here: a negative size passed by code
// is a bug and asserts.
#pragma once

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace urushi {

struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const Rgba8&) const = default;
};

struct Rgba16 {
  std::uint16_t r = 0, g = 0, b = 0, a = 0;
  bool operator==(const Rgba16&) const = default;
};

struct RgbaF {
  float r = 0, g = 0, b = 0, a = 0;
  bool operator==(const RgbaF&) const = default;
};

static_assert(sizeof(Rgba8) == 4 && sizeof(Rgba16) == 8 && sizeof(RgbaF) == 16, "pixels must be packed");

// Files claiming more than this per side are refused: no kiosk texture is that big, and a forged header
// must not make us allocate gigabytes.
inline constexpr int kMaxImageSide = 32768;

// Error unless 1 <= width, height <= kMaxImageSide; `where` is the file the size came from.
Status check_image_size(const std::string& where, long long width, long long height);

template <class Pixel>
class Image {
 public:
  using PixelType = Pixel;

  Image() = default;
  Image(int width, int height, Pixel fill = {})
      : width_(width), height_(height), pixels_(checked_count(width, height), fill) {}

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return pixels_.empty(); }
  std::size_t size() const { return pixels_.size(); }

  // (x, y) with y = 0 the top row.
  Pixel& at(int x, int y) { return pixels_[index(x, y)]; }
  const Pixel& at(int x, int y) const { return pixels_[index(x, y)]; }

  std::span<Pixel> row(int y) { return {pixels_.data() + row_start(y), static_cast<std::size_t>(width_)}; }
  std::span<const Pixel> row(int y) const { return {pixels_.data() + row_start(y), static_cast<std::size_t>(width_)}; }

  Pixel* data() { return pixels_.data(); }
  const Pixel* data() const { return pixels_.data(); }
  std::span<Pixel> pixels() { return pixels_; }
  std::span<const Pixel> pixels() const { return pixels_; }

  Image flipped_vertically() const {
    Image flipped;
    flipped.width_ = width_;
    flipped.height_ = height_;
    flipped.pixels_.reserve(pixels_.size());
    for (int y = height_ - 1; y >= 0; --y) {
      auto source = row(y);
      flipped.pixels_.insert(flipped.pixels_.end(), source.begin(), source.end());
    }
    return flipped;
  }

  bool operator==(const Image&) const = default;

 private:
  static std::size_t checked_count(int width, int height) {
    assert(width >= 0 && height >= 0);
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  std::size_t row_start(int y) const {
    assert(y >= 0 && y < height_);
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_);
  }
  std::size_t index(int x, int y) const {
    assert(x >= 0 && x < width_);
    return row_start(y) + static_cast<std::size_t>(x);
  }

  int width_ = 0;
  int height_ = 0;
  std::vector<Pixel> pixels_;
};

using ImageRgba8 = Image<Rgba8>;
using ImageRgba16 = Image<Rgba16>;
using ImageRgbaF = Image<RgbaF>;

// The same picture with alpha 255 everywhere: for pictures whose alpha is data (the makie pass leaves the metal
// coverage there), not transparency, before they are shown or stored.
inline ImageRgba8 opaque(ImageRgba8 image) {
  for (Rgba8& p : image.pixels()) p.a = 255;
  return image;
}

}  // namespace urushi
