#include "core/image/image_limits.h"

#include <cstdio>

namespace urushi {

std::string megapixels(long long pixels) {
  char text[32];
  // Small budgets (tests, a cropped sample) keep three digits rather than showing as 0.0.
  std::snprintf(text, sizeof text, pixels >= 1000000 ? "%.1f" : "%.3g", static_cast<double>(pixels) / 1e6);
  return text;
}

Status check_pixel_budget(const std::string& where, long long width, long long height, std::int64_t max_pixels,
                          const std::string& what) {
  const long long pixels = width * height;
  if (pixels <= max_pixels) return {};
  return error_at(where, what + std::to_string(width) + "x" + std::to_string(height) + " pixels (" +
                             megapixels(pixels) + " MP) is over the budget of " + megapixels(max_pixels) + " MP");
}

}  // namespace urushi
