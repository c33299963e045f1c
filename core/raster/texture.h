// A texture as OpenGL holds it after glTexImage2D: row 0 is the BOTTOM row of the image file (texture t = 0),
// RGBA8 or RGBA32F texels, and an optional mip chain made by a 2×2 box filter — `(a+b+c+d+2)>>2` per 8-bit
// channel, as docs/fixed_function.md §8 says. A level of odd size takes its last row or column
// from the clamped edge. A depth texture (ARB_depth_texture) is a Framebuffer's depth buffer taken over as
// 32-bit float texels, with no mip chain: GL_DEPTH_COMPONENT32F, which keeps the depths' bits. Textures are immutable
// once made, so many draws and threads may share one.
#pragma once

#include <cstdint>
#include <vector>

#include "core/base/result.h"
#include "core/image/image.h"
#include "core/raster/framebuffer.h"

namespace urushi {

class Texture {
 public:
  enum class Format : std::uint8_t { kRgba8, kRgbaF, kDepth };

  // 8-bit texels packed little-endian: r in the low byte, a in the high byte.
  struct Level {
    int width = 0;
    int height = 0;
    std::vector<std::uint32_t> texels8;
    std::vector<RgbaF> texelsf;
    std::vector<float> depth;
  };

  Texture() = default;
  // `where` names the source in the error message (a file path, "sphere map"…). Zero-sized images and images
  // larger than kMaxSize on a side are refused.
  static Result<Texture> from_image(const ImageRgba8& image, bool mipmapped, const std::string& where = "");
  static Result<Texture> from_image(const ImageRgbaF& image, bool mipmapped, const std::string& where = "");
  // Float texels already in the texture's row order (row 0 at t = 0, as a Framebuffer holds them), taken over
  // without a copy: for maps remade every frame.
  static Result<Texture> from_texels(int width, int height, std::vector<RgbaF> texels, bool mipmapped,
                                     const std::string& where = "");

  // The depth buffer of `framebuffer` (rows bottom-up, as texture rows are): glCopyTexImage2D of
  // GL_DEPTH_COMPONENT after a depth-only draw.
  static Result<Texture> from_depth(const Framebuffer& framebuffer, const std::string& where = "");

  static constexpr int kMaxSize = 16384;  // 2^14: keeps s·W·256 exact in the 8.8 fixed-point filter (2^22)

  Format format() const { return format_; }
  int width() const { return levels_.empty() ? 0 : levels_[0].width; }
  int height() const { return levels_.empty() ? 0 : levels_[0].height; }
  int level_count() const { return static_cast<int>(levels_.size()); }
  const Level& level(int i) const { return levels_[static_cast<std::size_t>(i)]; }
  bool empty() const { return levels_.empty(); }

 private:
  Format format_ = Format::kRgba8;
  std::vector<Level> levels_;
};

}  // namespace urushi
