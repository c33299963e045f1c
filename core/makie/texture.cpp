#include "core/makie/texture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/image/colour.h"
#include "core/image/text.h"

namespace urushi {
namespace {

constexpr int kBandRows = 32;

template <class Pixel, class Encode>
Image<Pixel> encode(const ImageRgbaF& d, glm::vec3 scale, ThreadPool& pool, Encode encode_pixel) {
  Image<Pixel> out(d.width(), d.height());
  const std::size_t bands = static_cast<std::size_t>((d.height() + kBandRows - 1) / kBandRows);
  pool.parallel_for(bands, [&](std::size_t band, unsigned) {
    const int y0 = static_cast<int>(band) * kBandRows, y1 = std::min(d.height(), y0 + kBandRows);
    for (int y = y0; y < y1; ++y) {
      const RgbaF* in = d.row(y).data();
      Pixel* o = out.row(y).data();
      for (int x = 0; x < d.width(); ++x) o[x] = encode_pixel(in[x], scale);
    }
  });
  return out;
}

// Box filter by an integer factor, in linear values.
ImageRgbaF shrink(const ImageRgbaF& image, int factor) {
  if (factor <= 1) return image;
  const int w = std::max(1, image.width() / factor), h = std::max(1, image.height() / factor);
  ImageRgbaF out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double r = 0, g = 0, b = 0, a = 0;
      int count = 0;
      for (int j = y * factor; j < std::min(image.height(), (y + 1) * factor); ++j)
        for (int i = x * factor; i < std::min(image.width(), (x + 1) * factor); ++i) {
          const RgbaF p = image.at(i, j);
          r += p.r, g += p.g, b += p.b, a += p.a, ++count;
        }
      out.at(x, y) = {float(r / count), float(g / count), float(b / count), float(a / count)};
    }
  return out;
}

void blit(ImageRgba8& target, const ImageRgba8& source, int x0, int y0) {
  for (int y = 0; y < source.height(); ++y)
    for (int x = 0; x < source.width(); ++x)
      if (x0 + x < target.width() && y0 + y < target.height()) target.at(x0 + x, y0 + y) = source.at(x, y);
}

Rgba8 srgb(glm::vec3 linear) {
  return {linear_to_srgb8(linear.x), linear_to_srgb8(linear.y), linear_to_srgb8(linear.z), 255};
}

}  // namespace

ImageRgba8 makie_texture(const ImageRgbaF& decomposition, glm::vec3 scale, ThreadPool& pool) {
  return encode<Rgba8>(decomposition, scale, pool, [](const RgbaF& t, glm::vec3 s) {
    return Rgba8{linear_to_srgb8(t.r * s.x), linear_to_srgb8(t.g * s.y), linear_to_srgb8(t.b * s.z),
                 float_to_unorm8(t.a)};
  });
}

ImageRgbaF makie_texture_linear(const ImageRgbaF& decomposition, glm::vec3 scale, ThreadPool& pool) {
  return encode<RgbaF>(decomposition, scale, pool, [](const RgbaF& t, glm::vec3 s) {
    return RgbaF{t.r * s.x, t.g * s.y, t.b * s.z, t.a};
  });
}

ImageRgba8 makie_preview(const ImageRgbaF& photo, const ImageRgbaF& decomposition, const MakieBasis& basis,
                         glm::vec3 scale, int panel_width) {
  const int factor = std::max(1, (photo.width() + panel_width - 1) / panel_width);
  const ImageRgbaF small_photo = shrink(photo, factor), small = shrink(decomposition, factor);
  // Small photos are enlarged by whole texels (nearest) so that a curator can see single texels.
  const int zoom = std::max(1, panel_width / 2 / std::max(1, small.width()));
  const int w = small.width() * zoom, h = small.height() * zoom;
  ImageRgba8 photo8(w, h), alpha8(w, h), residual8(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const RgbaF t = small_photo.at(x / zoom, y / zoom), d = small.at(x / zoom, y / zoom);
      photo8.at(x, y) = srgb(glm::vec3(t.r, t.g, t.b) * scale);
      const std::uint8_t a = float_to_unorm8(d.a);
      alpha8.at(x, y) = {a, a, a, 255};
      residual8.at(x, y) = srgb(glm::vec3(d.r, d.g, d.b) * scale);
    }

  constexpr int kMargin = 16, kLabel = 2 * kGlyphCellHeight + 4, kSwatch = 28;
  const int panel = std::max(w, text_width("alpha = p (metal)", 2));
  const int width = kMargin + 3 * (panel + kMargin);
  const int height = kMargin + kLabel + h + kMargin + kSwatch + kLabel + kMargin;
  ImageRgba8 picture(width, height, Rgba8{40, 40, 40, 255});
  const Rgba8 ink{235, 235, 235, 255};
  const char* labels[3] = {"photo", "alpha = p (metal)", "residual (urushi)"};
  const ImageRgba8* panels[3] = {&photo8, &alpha8, &residual8};
  for (int i = 0; i < 3; ++i) {
    const int x = kMargin + i * (panel + kMargin);
    draw_text(picture, x, kMargin, labels[i], ink, 2);
    blit(picture, *panels[i], x, kMargin + kLabel);
  }
  // Swatches: the colours the decomposition used, through the same scale.
  const int sy = kMargin + kLabel + h + kMargin;
  int sx = kMargin;
  auto swatch = [&](const std::string& name, glm::vec3 colour) {
    fill_rect(picture, sx, sy, kSwatch, kSwatch, srgb(colour * scale));
    draw_text(picture, sx + kSwatch + 6, sy + (kSwatch - kGlyphCapHeight * 2) / 2, name, ink, 2);
    sx += kSwatch + 12 + text_width(name, 2) + 2 * kMargin;
  };
  for (int l = 0; l < basis.urushi_count; ++l) swatch("urushi " + std::to_string(l + 1), basis.columns[l]);
  swatch("metal", basis.metal);
  char line[128];
  std::snprintf(line, sizeof line, "condition %.3g", basis.condition);
  draw_text(picture, kMargin, sy + kSwatch + 6, line, ink, 2);
  return picture;
}

}  // namespace urushi
