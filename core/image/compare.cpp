#include "core/image/compare.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace urushi {
namespace {

int pixel_difference(const Rgba8& p, const Rgba8& q) {
  return std::max({std::abs(p.r - q.r), std::abs(p.g - q.g), std::abs(p.b - q.b), std::abs(p.a - q.a)});
}

}  // namespace

std::string ImageDiff::summary() const {
  char text[200];
  if (!same_size()) {
    std::snprintf(text, sizeof text, "sizes differ: %dx%d vs %dx%d", width, height, other_width, other_height);
  } else {
    long total = static_cast<long>(width) * height;
    std::snprintf(text, sizeof text, "%ld of %ld pixels differ by more than %d (largest difference %d; %.2f%% within)",
                  pixels_over, total, tolerance, max_channel_diff, 100.0 * fraction_within);
  }
  return text;
}

ImageDiff compare(const ImageRgba8& a, const ImageRgba8& b, int tolerance) {
  ImageDiff diff;
  diff.width = a.width();
  diff.height = a.height();
  diff.other_width = b.width();
  diff.other_height = b.height();
  diff.tolerance = tolerance;
  if (!diff.same_size()) {
    diff.pixels_over = std::max(static_cast<long>(a.size()), static_cast<long>(b.size()));
    diff.max_channel_diff = 255;
    diff.fraction_within = 0;
    return diff;
  }
  auto pa = a.pixels();
  auto pb = b.pixels();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    int d = pixel_difference(pa[i], pb[i]);
    diff.max_channel_diff = std::max(diff.max_channel_diff, d);
    if (d > tolerance) ++diff.pixels_over;
  }
  if (!pa.empty()) {
    diff.fraction_within = 1.0 - static_cast<double>(diff.pixels_over) / static_cast<double>(pa.size());
  }
  return diff;
}

ImageRgba8 diff_image(const ImageRgba8& a, const ImageRgba8& b, int tolerance) {
  const int width = std::max(a.width(), b.width());
  const int height = std::max(a.height(), b.height());
  const int within = std::max(tolerance, 1);  // so a difference of 1 is visible even at tolerance 0
  ImageRgba8 out(width, height, Rgba8{0, 0, 0, 255});
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      bool in_a = x < a.width() && y < a.height();
      bool in_b = x < b.width() && y < b.height();
      Rgba8& o = out.at(x, y);
      if (!in_a || !in_b) {
        o = {255, 0, 0, 255};
        continue;
      }
      int d = pixel_difference(a.at(x, y), b.at(x, y));
      if (d == 0) continue;
      if (d <= tolerance) {
        auto grey = static_cast<std::uint8_t>(64 + 191 * d / within);
        o = {grey, grey, grey, 255};
      } else {
        int excess = d - tolerance, range = std::max(255 - tolerance, 1);
        o = {static_cast<std::uint8_t>(128 + 127 * excess / range), 0, 0, 255};
      }
    }
  }
  return out;
}

}  // namespace urushi
