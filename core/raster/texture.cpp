#include "core/raster/texture.h"

#include <algorithm>
#include <string>

namespace urushi {
namespace {

Status check_size(int width, int height, const std::string& where) {
  if (width <= 0 || height <= 0) return error_at(where, "texture has zero size");
  if (width > Texture::kMaxSize || height > Texture::kMaxSize)
    return error_at(where, "texture of " + std::to_string(width) + "x" + std::to_string(height) +
                               " exceeds the limit of " + std::to_string(Texture::kMaxSize) + " per side");
  return {};
}

std::uint32_t pack(const Rgba8& p) {
  return std::uint32_t{p.r} | (std::uint32_t{p.g} << 8) | (std::uint32_t{p.b} << 16) | (std::uint32_t{p.a} << 24);
}

// Next level by a 2×2 box filter; with an odd source size the missing texels are the clamped edge.
template <class Texel, class Average>
std::vector<Texel> downsample(const std::vector<Texel>& src, int w, int h, int nw, int nh, Average average) {
  std::vector<Texel> dst(static_cast<std::size_t>(nw) * static_cast<std::size_t>(nh));
  for (int y = 0; y < nh; ++y) {
    int y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
    for (int x = 0; x < nw; ++x) {
      int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
      auto at = [&](int xx, int yy) { return src[static_cast<std::size_t>(yy) * w + xx]; };
      dst[static_cast<std::size_t>(y) * nw + x] = average(at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1));
    }
  }
  return dst;
}

std::uint32_t average8(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
  std::uint32_t out = 0;
  for (int shift = 0; shift < 32; shift += 8) {
    std::uint32_t sum = ((a >> shift) & 255) + ((b >> shift) & 255) + ((c >> shift) & 255) + ((d >> shift) & 255);
    out |= ((sum + 2) >> 2) << shift;
  }
  return out;
}

RgbaF averagef(const RgbaF& a, const RgbaF& b, const RgbaF& c, const RgbaF& d) {
  return {(a.r + b.r + c.r + d.r) * 0.25f, (a.g + b.g + c.g + d.g) * 0.25f, (a.b + b.b + c.b + d.b) * 0.25f,
          (a.a + b.a + c.a + d.a) * 0.25f};
}

template <class Texel>
void build_chain(std::vector<Texture::Level>& levels, std::vector<Texel> Texture::Level::*texels, bool mipmapped) {
  while (mipmapped) {
    const Texture::Level& last = levels.back();
    if (last.width == 1 && last.height == 1) break;
    Texture::Level next;
    next.width = std::max(1, last.width / 2);
    next.height = std::max(1, last.height / 2);
    if constexpr (std::is_same_v<Texel, std::uint32_t>) {
      next.*texels = downsample(last.*texels, last.width, last.height, next.width, next.height, average8);
    } else {
      next.*texels = downsample(last.*texels, last.width, last.height, next.width, next.height, averagef);
    }
    levels.push_back(std::move(next));
  }
}

}  // namespace

Result<Texture> Texture::from_image(const ImageRgba8& image, bool mipmapped, const std::string& where) {
  if (Status s = check_size(image.width(), image.height(), where); !s) return s.error();
  Texture texture;
  texture.format_ = Format::kRgba8;
  Level base;
  base.width = image.width();
  base.height = image.height();
  base.texels8.resize(static_cast<std::size_t>(base.width) * static_cast<std::size_t>(base.height));
  for (int y = 0; y < base.height; ++y) {  // image rows run top-down, texture rows bottom-up
    const auto src = image.row(base.height - 1 - y);
    std::uint32_t* dst = &base.texels8[static_cast<std::size_t>(y) * base.width];
    for (int x = 0; x < base.width; ++x) dst[x] = pack(src[static_cast<std::size_t>(x)]);
  }
  texture.levels_.push_back(std::move(base));
  build_chain(texture.levels_, &Level::texels8, mipmapped);
  return texture;
}

Result<Texture> Texture::from_image(const ImageRgbaF& image, bool mipmapped, const std::string& where) {
  if (Status s = check_size(image.width(), image.height(), where); !s) return s.error();
  Texture texture;
  texture.format_ = Format::kRgbaF;
  Level base;
  base.width = image.width();
  base.height = image.height();
  base.texelsf.resize(static_cast<std::size_t>(base.width) * static_cast<std::size_t>(base.height));
  for (int y = 0; y < base.height; ++y) {
    const auto src = image.row(base.height - 1 - y);
    std::copy(src.begin(), src.end(), base.texelsf.begin() + static_cast<std::ptrdiff_t>(y) * base.width);
  }
  texture.levels_.push_back(std::move(base));
  build_chain(texture.levels_, &Level::texelsf, mipmapped);
  return texture;
}

Result<Texture> Texture::from_texels(int width, int height, std::vector<RgbaF> texels, bool mipmapped,
                                     const std::string& where) {
  if (Status s = check_size(width, height, where); !s) return s.error();
  if (texels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    return error_at(where, "has " + std::to_string(texels.size()) + " texels for " + std::to_string(width) + "x" +
                               std::to_string(height));
  Texture texture;
  texture.format_ = Format::kRgbaF;
  Level base;
  base.width = width;
  base.height = height;
  base.texelsf = std::move(texels);
  texture.levels_.push_back(std::move(base));
  build_chain(texture.levels_, &Level::texelsf, mipmapped);
  return texture;
}

Result<Texture> Texture::from_depth(const Framebuffer& framebuffer, const std::string& where) {
  if (Status s = check_size(framebuffer.width(), framebuffer.height(), where); !s) return s.error();
  Texture texture;
  texture.format_ = Format::kDepth;
  Level base;
  base.width = framebuffer.width();
  base.height = framebuffer.height();
  base.depth.resize(static_cast<std::size_t>(base.width) * static_cast<std::size_t>(base.height));
  for (int y = 0; y < base.height; ++y) {
    const float* row = framebuffer.depth_row(y);
    std::copy(row, row + base.width, base.depth.begin() + static_cast<std::ptrdiff_t>(y) * base.width);
  }
  texture.levels_.push_back(std::move(base));
  return texture;
}

}  // namespace urushi
